// A file or a folder of files played as a stream (source.pcd, source.images): the files in name
// order, and when they are named the way PCL's grabbers name them (frame_YYYYMMDDTHHMMSS.ffffff),
// the times they were taken, so that a recording plays at its own pace.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ptg::source {

struct SequenceFile {
  std::filesystem::path path;
  std::optional<std::int64_t> taken_ns;  // nanoseconds after the first file, from the name
};

// `extensions` lower case with the dot (".pcd"). Throws std::runtime_error naming the path when
// it does not exist, is a folder without a single matching file, or a file of another kind.
std::vector<SequenceFile> list_sequence(const std::filesystem::path& path,
                                        const std::vector<std::string>& extensions);

// Nanoseconds since the epoch (UTC) of a name like frame_20121214T142255.814212.pcd, or nullopt.
// Integer so that differences of microsecond names stay exact (a double of 1.3e9 s does not).
std::optional<std::int64_t> stamp_from_name(const std::string& file_name);

}  // namespace ptg::source
