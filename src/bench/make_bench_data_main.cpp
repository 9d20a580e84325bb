// binpick_make_bench_data: writes a seeded dataset of simulated scans in the BOP format and
// in binpick's own format (bench/bop_writer.h), for `binpick bench`. Not installed.
//
//   binpick_make_bench_data --cell robots/platform1.cell.yaml --object objects/t_part/object.yaml
//                           --out benchmarks/data/platform1 --scans 10 --seed 1
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "binpick/bench/bop_writer.h"
#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/objects/object_model.h"

int main(int argc, char** argv) {
  CLI::App app{"Writes simulated scans as a BOP dataset and as binpick scan directories"};
  std::string cell_path, out_dir;
  std::vector<std::string> objects;
  binpick::BopExportOptions options;
  options.scans.scans = 10;
  app.add_option("--cell", cell_path, "cell file")->required();
  app.add_option("--object", objects, "object.yaml of a part type (repeatable)")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--scans", options.scans.scans, "number of scans")->check(CLI::Range(1, 100000));
  app.add_option("--seed", options.scans.seed, "seed");
  app.add_option("--parts", options.scans.pile.part_count, "parts per fill (0: a realistically filled bin)");
  app.add_option("--downsample", options.scans.scanner.downsample, "render at the sensor resolution divided by this")
      ->check(CLI::Range(1, 16));
  app.add_option("--depth-scale-mm", options.depth_scale_mm, "depth PNG unit in mm");
  app.add_option("--min-visible", options.min_visible_fraction, "visible fraction an estimate needs")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);
  try {
    const binpick::Cell cell = binpick::load_cell(cell_path);
    std::vector<binpick::ObjectModel> models;
    for (const std::string& o : objects) models.push_back(binpick::load_object_model(o));
    std::vector<const binpick::ObjectModel*> types;
    for (const binpick::ObjectModel& m : models) types.push_back(&m);
    const binpick::BopExportSummary s = binpick::write_bop_dataset(cell, types, out_dir, options);
    std::printf("%d images in %s (BOP, mapping %s) and %s/binpick (%.2f MiB)\n", s.images, out_dir.c_str(),
                s.mapping_file.c_str(), out_dir.c_str(), static_cast<double>(s.binpick.bytes) / (1024.0 * 1024.0));
    return 0;
  } catch (const binpick::InputError& e) {
    std::fprintf(stderr, "binpick_make_bench_data: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "binpick_make_bench_data: internal error: %s\n", e.what());
    return 3;
  }
}
