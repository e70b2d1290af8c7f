#pragma once
/// Private to output/: writing and reading /physim/checkpoint in an open file.
#include <hdf5.h>

#include "physim/output/checkpoint_io.hpp"

namespace physim::output {

/// Makes `record` /physim/checkpoint under `physim`. The first is created in
/// place; each later one is written into /physim/checkpoint_spare (the
/// previous checkpoint but one, reused in place; a dataset whose length changed
/// is replaced), and then the two groups swap names, so that the file as the last
/// flush left it names one whole checkpoint (checkpoint_io.cpp says why). @throws h5::H5CallError.
void write_checkpoint_group(hid_t physim, const CheckpointRecord& record);

/// Reads /physim/checkpoint under `physim`. @throws h5::H5CallError when it
/// is missing or incomplete.
CheckpointRecord read_checkpoint_group(hid_t physim);

}  // namespace physim::output
