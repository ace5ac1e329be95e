#include "components/record/core/mcap_reader.hpp"

#include <algorithm>
#include <exception>
#include <memory>
#include <vector>

#include "components/record/core/mcap_scanner.hpp"

namespace ptg::record {
namespace {

using detail::InputFile;
using detail::Scanner;

// A message with its own copy of the payload, which in the view points into a scanner's buffer.
McapMessage owned(const McapMessageView& view) {
  return McapMessage{view.channel_id,
                     view.sequence,
                     view.log_time_ns,
                     view.publish_time_ns,
                     {view.payload.begin(), view.payload.end()}};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// McapReader

McapContents McapReader::read_all(const std::filesystem::path& path) const {
  McapContents contents;
  McapVisitor visitor;
  visitor.on_message = [&contents](const McapMessageView& view) {
    contents.messages.push_back(owned(view));
  };
  static_cast<McapScanResult&>(contents) = scan(path, visitor);
  return contents;
}

McapScanResult McapReader::scan(const std::filesystem::path& path,
                                const McapVisitor& visitor) const {
  InputFile file(path);
  return Scanner(file, options_, visitor).run();
}

std::optional<McapSummary> McapReader::read_summary(const std::filesystem::path& path) const {
  InputFile file(path);
  std::vector<std::byte> buffer;
  return detail::read_summary_section(file, options_, buffer);
}

// ---------------------------------------------------------------------------------------------
// McapCursor

struct McapCursor::Impl {
  Impl(const std::filesystem::path& file_path, McapReadOptions read_options)
      : path(file_path), options(read_options), file(path) {
    read_summary_up_front();
  }

  // A pass reports each schema and channel once, when first seen; they are kept here so that
  // the player can look up any message's channel.
  McapVisitor keeping_definitions() {
    McapVisitor keeper;
    keeper.on_schema = [this](const McapSchema& schema) {
      schemas.insert_or_assign(schema.id, schema);
    };
    keeper.on_channel = [this](const McapChannel& channel) {
      channels.insert_or_assign(channel.id, channel);
    };
    return keeper;
  }

  // Fills schemas and channels from the summary, so that a player can list the topics before
  // playing. Its own file handle, so the scanner's position stays where it is.
  void read_summary_up_front() {
    InputFile summary_file(path);
    std::vector<std::byte> buffer;
    try {
      summary = detail::read_summary_section(summary_file, options, buffer);
    } catch (const McapFormatError&) {
      // Not an error yet: read_all reports a bad summary at the Footer, after every message,
      // and so does the pass when it gets there. Until then the cursor plays without it.
      summary.reset();
    }
    largest_buffer = std::max(largest_buffer, buffer.capacity());
    if (!summary.has_value()) return;
    for (const McapSchema& schema : summary->schemas) {
      if (schema.id != 0) schemas.insert_or_assign(schema.id, schema);  // 0: invalid, ignored
    }
    for (const McapChannel& channel : summary->channels) {
      channels.insert_or_assign(channel.id, channel);
    }
  }

  [[nodiscard]] std::size_t largest_buffer_bytes() const {
    return std::max(largest_buffer, scanner->buffer_capacity());
  }

  // Declared in the order they are built: the file refers to `path`, the scanner to `file`,
  // `options` and `visitor`; all stay put because the cursor holds the Impl by pointer.
  const std::filesystem::path path;
  const McapReadOptions options;
  const McapVisitor visitor = keeping_definitions();
  InputFile file;
  // Never null; a pointer because a Scanner, bound to its file, cannot be assigned.
  std::unique_ptr<Scanner> scanner = std::make_unique<Scanner>(file, options, visitor);
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::optional<McapSummary> summary;
  // The error that stopped the pass; next() repeats it until rewind().
  std::exception_ptr failure;
  // Of the buffers released so far: the summary's, and those of earlier passes.
  std::size_t largest_buffer = 0;
};

McapCursor::McapCursor(const std::filesystem::path& path, McapReadOptions options)
    : impl_(std::make_unique<Impl>(path, options)) {}

McapCursor::~McapCursor() = default;
McapCursor::McapCursor(McapCursor&&) noexcept = default;
McapCursor& McapCursor::operator=(McapCursor&&) noexcept = default;

std::optional<McapMessage> McapCursor::next() {
  if (impl_->failure) std::rethrow_exception(impl_->failure);
  std::optional<McapMessageView> view;
  try {
    view = impl_->scanner->next_message();
  } catch (const std::exception&) {
    // The pass stopped part-way through a record; going on from there would hand out messages
    // that read_all never returns.
    impl_->failure = std::current_exception();
    throw;
  }
  if (!view.has_value()) return std::nullopt;
  return owned(*view);
}

void McapCursor::rewind() {
  impl_->largest_buffer = impl_->largest_buffer_bytes();
  try {
    impl_->scanner = std::make_unique<Scanner>(impl_->file, impl_->options, impl_->visitor);
  } catch (const std::exception&) {
    // The old pass lost its file position to the failed start: it cannot go on either.
    impl_->failure = std::current_exception();
    throw;
  }
  impl_->failure = nullptr;
}

const std::map<std::uint16_t, McapSchema>& McapCursor::schemas() const {
  return impl_->schemas;
}

const std::map<std::uint16_t, McapChannel>& McapCursor::channels() const {
  return impl_->channels;
}

const std::optional<McapSummary>& McapCursor::summary() const {
  return impl_->summary;
}

bool McapCursor::truncated() const {
  return truncated_at().has_value();
}

std::optional<std::uint64_t> McapCursor::truncated_at() const {
  return impl_->scanner->result().truncated_at;
}

const std::string& McapCursor::truncation_reason() const {
  return impl_->scanner->result().truncation_reason;
}

std::size_t McapCursor::largest_buffer_bytes() const {
  return impl_->largest_buffer_bytes();
}

}  // namespace ptg::record
