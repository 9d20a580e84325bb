// binpick_make_scans: writes a small seeded dataset of simulated scans (recorded-scan
// directories with ground truth) for the planning benchmarks. Not installed.
//
//   binpick_make_scans --cell robots/platform1.cell.yaml --object objects/t_part/object.yaml
//                      --out data/scans_p1 --scans 20 --seed 1 --downsample 4
#include "sim/dataset_tool.h"

int main(int argc, char** argv) {
  CLI::App app{"Writes a dataset of simulated scans with ground truth"};
  binpick::dataset_tool::Args args;
  binpick::ScanDatasetOptions options;
  binpick::dataset_tool::add_options(app, &args, &options);
  CLI11_PARSE(app, argc, argv);
  return binpick::dataset_tool::run("binpick_make_scans", args, [&](const binpick::Cell& cell, const auto& types) {
    const binpick::ScanDatasetSummary s = binpick::write_scan_dataset(cell, types, args.out_dir, options);
    std::printf("%zu scans, %d estimates, %d fills, %.2f MiB in %s\n", s.scan_dirs.size(), s.estimates, s.fills,
                static_cast<double>(s.bytes) / (1024.0 * 1024.0), args.out_dir.c_str());
  });
}
