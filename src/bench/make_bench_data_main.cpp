// binpick_make_bench_data: writes a seeded dataset of simulated scans in the BOP format and
// in binpick's own format (bench/bop_writer.h), for `binpick bench`. Not installed.
//
//   binpick_make_bench_data --cell robots/platform1.cell.yaml --object objects/t_part/object.yaml
//                           --out benchmarks/data/platform1 --scans 10 --seed 1
#include "binpick/bench/bop_writer.h"
#include "sim/dataset_tool.h"

int main(int argc, char** argv) {
  CLI::App app{"Writes simulated scans as a BOP dataset and as binpick scan directories"};
  binpick::dataset_tool::Args args;
  binpick::BopExportOptions options;
  options.scans.scans = 10;
  binpick::dataset_tool::add_options(app, &args, &options.scans);
  app.add_option("--depth-scale-mm", options.depth_scale_mm, "depth PNG unit in mm");
  app.add_option("--min-visible", options.min_visible_fraction, "visible fraction an estimate needs")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);
  return binpick::dataset_tool::run("binpick_make_bench_data", args, [&](const binpick::Cell& cell, const auto& types) {
    const binpick::BopExportSummary s = binpick::write_bop_dataset(cell, types, args.out_dir, options);
    std::printf("%d images in %s (BOP, mapping %s) and %s/binpick (%.2f MiB)\n", s.images, args.out_dir.c_str(),
                s.mapping_file.c_str(), args.out_dir.c_str(), static_cast<double>(s.binpick.bytes) / (1024.0 * 1024.0));
  });
}
