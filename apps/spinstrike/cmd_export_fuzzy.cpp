// spinstrike export-fuzzy — the tilt controllers as files a peer fuzzy library can run.
#include <cstdio>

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
      "then prints per file the Centroid resolution N chosen from the sets and the proven bound on\n"
      "|peer - spinstrike| (deg), and the files written.\n"
      "Example: spinstrike export-fuzzy --fuzzy configs/fuzzy-default.yml --format fll --out out/fll");
  sub->add_option("--fuzzy", args->fuzzy, "Fuzzy parameter file (format spinstrike-fuzzy)")->required();
  sub->add_option("--format", args->format, "fll (fuzzylite 6) or fis (MATLAB)")
      ->check(CLI::IsMember({"fll", "fis"}))
      ->capture_default_str();
  sub->add_option("--out", args->out, "Output folder (created if missing)")->required();
  sub->add_option("--resolution", args->resolution,
                  "Centroid resolution N, cells over the tilt range (MATLAB: NumSamplePoints N + 2). Default: per\n"
                  "file, the first N whose sampling bound is <= 0.001 deg (docs/fuzzy.md)")
      ->check(CLI::Range(2, kMaxCentroidResolution));
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      auto params = LoadFuzzyParams(args->fuzzy);
      if (!params) return Fail("export-fuzzy", params.error());
      if (auto st = EnsureDirectory(args->out); !st) return Fail("export-fuzzy", st.error());
      const bool fll = args->format == "fll";
      std::string written;
      for (SpinClass spin : {SpinClass::kTop, SpinClass::kBack}) {
        const std::string name = std::string(spin == SpinClass::kTop ? "topspin" : "backspin") + (fll ? ".fll" : ".fis");
        const std::string path = JoinPath(args->out, name);
        const CentroidSampling sampling = args->resolution > 0
                                              ? CentroidSamplingBound(*params, spin, args->resolution)
                                              : ChooseCentroidResolution(*params, spin);
        const std::string text =
            fll ? ToFll(*params, spin, sampling.resolution) : ToFis(*params, spin, sampling.resolution);
        if (auto st = WriteFileAtomically(path, text); !st) return Fail("export-fuzzy", st.error());
        written += " " + path;
        std::printf("%s: Centroid resolution %d%s, |%s - spinstrike| <= %.3g deg (sampling)", name.c_str(),
                    sampling.resolution,
                    fll ? "" : (" (NumSamplePoints " + std::to_string(sampling.resolution + 2) + ")").c_str(),
                    fll ? "fuzzylite" : "evalfis", sampling.sampling_deg);
        if (fll) std::printf(" + %.3g deg (fuzzylite's 1e-6 tolerances)", sampling.tolerance_deg);
        std::printf("\n");
        const double total = sampling.sampling_deg + (fll ? sampling.tolerance_deg : 0.0);
        if (!(total <= 0.01))
          std::fprintf(stderr,
                       "export-fuzzy: warning: %s: the bound exceeds 0.01 deg (%s); docs/fuzzy.md, \"Cross-check "
                       "with fuzzylite\"\n",
                       name.c_str(),
                       sampling.sampling_deg > 0.01 ? "raise --resolution"
                                                    : "fuzzylite's tolerance: evaluate after fl::fuzzylite::setMachEps(1e-12)");
      }
      std::printf("wrote:%s\n", written.c_str());
      std::fflush(stdout);
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(70, RegisterExportFuzzy);

}  // namespace
}  // namespace spinstrike::cli
