/// @file
/// @brief Opening input files, and quoting what they hold in messages, the same way for every
/// reader (meshes, grasps, task wrenches, the viewer's results and surfaces).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace graspq {

/// Opens `path` for reading (binary: no newline translation).
/// @throws InputError "<path>: is a directory, not a <kind>" or "<path>: cannot open <kind> (<the
/// system's reason>)", `kind` being what the file should be ("grasp file", "mesh file", ...).
std::ifstream openInputFile(const std::filesystem::path& path, std::string_view kind);

/// At most 40 bytes of `text`, in single quotes, with the bytes outside printable ASCII written
/// as \xNN, so that a message stays one printable line whatever the file holds.
std::string quoteForMessage(std::string_view text);

}  // namespace graspq
