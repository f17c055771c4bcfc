# Rigs of N >= 2 cameras: import-rig as a user runs it (exit codes, messages, nothing written
# on bad input) and the shipped configs/rig-lfg.yml against the source's own triangulation.
spinstrike_test(rig_cli_test SOURCES import_rig_cli_test.cpp LIBS spinstrike_params LABELS cli)
spinstrike_test(rig_lfg_test SOURCES lfg_rig_test.cpp LIBS spinstrike_params spinstrike_io)
