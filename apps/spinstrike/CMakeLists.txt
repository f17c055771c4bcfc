# The `spinstrike` executable: thin front ends, one file per subcommand (cmd_*.cpp), each
# registering itself with cli::CommandRegistry. The libraries each subcommand calls:
#   simulate          sim, render, closed_loop (the runtime controller), practice, params, report
#   import-rig        rig_import (params)
#   stereo-calibrate  calib
#   extract-dataset   dataset (vision, triangulation), tracks (free-running cameras)
#   tune-detector     dataset (detector_tuning: vision, triangulation)
#   fit-physics       fit
#   fit-regressors    fit
#   tune-fuzzy        tune, evaluate (the controller's inputs)
#   evaluate-dataset  evaluate
#   export-fuzzy      fuzzy_io, params
#   replay            evaluate
file(GLOB SPINSTRIKE_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(spinstrike main.cpp cli.cpp ${SPINSTRIKE_CMD_SOURCES})
target_link_libraries(spinstrike PRIVATE spinstrike_sim spinstrike_render spinstrike_closed_loop spinstrike_practice spinstrike_calib
  spinstrike_dataset spinstrike_tracks spinstrike_rig_import spinstrike_fit spinstrike_tune spinstrike_evaluate spinstrike_fuzzy_io spinstrike_params
  spinstrike_report CLI11::CLI11 spinstrike_warnings)
# The source tree's configs/: where a build-tree executable finds its shipped defaults (an
# installed one finds share/spinstrike/configs beside its bin/; cli.hpp ShippedConfigDir).
target_compile_definitions(spinstrike PRIVATE SPINSTRIKE_VERSION="${PROJECT_VERSION}"
  SPINSTRIKE_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
