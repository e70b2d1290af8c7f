#pragma once
/// Private to output/: writing /physim/checkpoint into an open file.
#include <hdf5.h>

#include "physim/output/checkpoint_io.hpp"

namespace physim::output {

/// Creates /physim/checkpoint under `physim` or overwrites it in place (a
/// dataset whose length changed is replaced). @throws h5::H5CallError.
void write_checkpoint_group(hid_t physim, const CheckpointRecord& record);

}  // namespace physim::output
