// spinstrike export-fuzzy — the tilt controllers as files a peer fuzzy library can run.
#include <iostream>

#include "cli.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike::cli {
namespace {

void RegisterExportFuzzy(CLI::App& app, Runner& runner) {
  struct Args {
    std::string fuzzy, format = "fll", out;
    int resolution = 0;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "export-fuzzy",
      "Export the racket tilt controllers of a fuzzy.yml for a peer fuzzy library.\n"
      "Writes into --out: topspin.fll and backspin.fll (fuzzylite 6 FLL; inputs z_hp, spin = |a_z/v_y|,\n"
      "output tilt; numbers with 17 significant digits) or topspin.fis and backspin.fis (MATLAB FIS),\n"
      "and prints the files written.\n"
      "Example: spinstrike export-fuzzy --fuzzy configs/fuzzy-default.yml --format fll --out out/fll");
  sub->add_option("--fuzzy", args->fuzzy, "Fuzzy parameter file (format spinstrike-fuzzy)")->required();
  sub->add_option("--format", args->format, "fll (fuzzylite 6) or fis (MATLAB)")
      ->check(CLI::IsMember({"fll", "fis"}))
      ->capture_default_str();
  sub->add_option("--out", args->out, "Output folder (created if missing)")->required();
  sub->add_option("--resolution", args->resolution,
                  "Centroid resolution written into the FLL engine (default 100, fuzzylite's own)")
      ->check(CLI::Range(2, 100000000));
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      auto params = LoadFuzzyParams(args->fuzzy);
      if (!params) return Fail("export-fuzzy", params.error());
      if (auto st = EnsureDirectory(args->out); !st) return Fail("export-fuzzy", st.error());
      const bool fll = args->format == "fll";
      const int resolution = args->resolution > 0 ? args->resolution : (fll ? 100 : 101);
      std::cout << "wrote:";
      for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
        const std::string name = std::string(spin == SpinClass::kTop ? "topspin" : "backspin") + (fll ? ".fll" : ".fis");
        const std::string path = JoinPath(args->out, name);
        const std::string text = fll ? ToFll(*params, spin, resolution) : ToFis(*params, spin, resolution);
        if (auto st = WriteFileAtomically(path, text); !st) return Fail("export-fuzzy", st.error());
        std::cout << " " << path;
      }
      std::cout << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(70, RegisterExportFuzzy);

}  // namespace
}  // namespace spinstrike::cli
