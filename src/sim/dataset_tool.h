// The command line shared by the programs that write simulated datasets
// (binpick_make_scans, binpick_make_bench_data): the cell, the part types, the output
// folder and the simulation's options; loading the models; exit codes 2 (bad input, the
// message names the file and key) and 3 (internal error).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/objects/object_model.h"
#include "binpick/sim/scan_dataset.h"

namespace binpick::dataset_tool {

struct Args {
  std::string cell_path, out_dir;
  std::vector<std::string> objects;
};

inline void add_options(CLI::App& app, Args* args, ScanDatasetOptions* options) {
  app.add_option("--cell", args->cell_path, "cell file")->required();
  app.add_option("--object", args->objects, "object.yaml of a part type (repeatable)")->required();
  app.add_option("--out", args->out_dir, "output directory")->required();
  app.add_option("--scans", options->scans, "number of scans")->check(CLI::Range(1, 100000));
  app.add_option("--seed", options->seed, "seed");
  app.add_option("--parts", options->pile.part_count, "parts per fill (0: a realistically filled bin)");
  app.add_option("--downsample", options->scanner.downsample, "render at the sensor resolution divided by this")
      ->check(CLI::Range(1, 16));
}

// Loads the cell and the part types and calls write(cell, types); returns the exit code.
inline int run(const char* program, const Args& args,
               const std::function<void(const Cell&, const std::vector<const ObjectModel*>&)>& write) {
  try {
    const Cell cell = load_cell(args.cell_path);
    std::vector<ObjectModel> models;
    for (const std::string& o : args.objects) models.push_back(load_object_model(o));
    std::vector<const ObjectModel*> types;
    for (const ObjectModel& m : models) types.push_back(&m);
    write(cell, types);
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
    return 3;
  }
}

}  // namespace binpick::dataset_tool
