#include "strand/io/checkpoint_codec.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <array>
#include <complex>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "strand/error.hpp"

namespace strand {
namespace {
using Tag = CheckpointWriter::Tag;
constexpr std::string_view magic = "STRANDCK";
constexpr std::uint32_t format_version = 1;
constexpr std::size_t header_size =
    magic.size() + sizeof(std::uint32_t) + sizeof(std::uint64_t) + sizeof(std::uint32_t);

template <class T>
void append(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}
// (the caller has checked that the bytes are there)
template <class T>
T load(std::string_view bytes, std::size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  return value;
}

std::uint32_t crc32_of(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // (zlib takes the length as a uInt: feed a payload beyond 4 GiB in pieces)
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t piece = std::min<std::size_t>(bytes.size() - at, std::numeric_limits<uInt>::max());
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(piece));
    at += piece;
  }
  return static_cast<std::uint32_t>(crc);
}

const char* name_of(Tag tag) {
  switch (tag) {
    case Tag::real:
      return "a number";
    case Tag::integer:
      return "an integer";
    case Tag::reals:
      return "an array of numbers";
    case Tag::complexes:
      return "an array of complex numbers";
    case Tag::text:
      return "a text";
    case Tag::section:
      return "a section";
  }
  return "an unknown record";
}

// A key as read (from a damaged file it may hold any byte), printable on one line.
std::string printable(std::string_view key) {
  std::string out(key);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return out;
}
}  // namespace

void CheckpointWriter::put_record(Tag tag, std::string_view key, const void* value, std::size_t size) {
  if (key.size() > std::numeric_limits<std::uint8_t>::max())
    throw std::logic_error(fmt::format("checkpoint key '{}' longer than 255 bytes", key));
  append(records_, static_cast<std::uint8_t>(tag));
  append(records_, static_cast<std::uint8_t>(key.size()));
  records_ += key;
  append(records_, static_cast<std::uint64_t>(size));
  // (an empty array's data() may be null, which append(ptr, 0) must not see)
  if (size > 0) records_.append(static_cast<const char*>(value), size);
}

void CheckpointWriter::put(std::string_view key, double value) { put_record(Tag::real, key, &value, sizeof value); }
void CheckpointWriter::put(std::string_view key, std::int64_t value) {
  put_record(Tag::integer, key, &value, sizeof value);
}
void CheckpointWriter::put(std::string_view key, std::span<const double> values) {
  put_record(Tag::reals, key, values.data(), values.size_bytes());
}
void CheckpointWriter::put(std::string_view key, const Eigen::ArrayXd& values) {
  put_record(Tag::reals, key, values.data(), sizeof(double) * static_cast<std::size_t>(values.size()));
}
void CheckpointWriter::put(std::string_view key, const Eigen::ArrayXcd& values) {
  put_record(Tag::complexes, key, values.data(),
             sizeof(std::complex<double>) * static_cast<std::size_t>(values.size()));
}
void CheckpointWriter::put(std::string_view key, std::string_view text) {
  put_record(Tag::text, key, text.data(), text.size());
}
void CheckpointWriter::put_section(std::string_view key, std::string_view records) {
  put_record(Tag::section, key, records.data(), records.size());
}

std::string CheckpointWriter::file() const {
  std::string out(magic);
  append(out, format_version);
  append(out, static_cast<std::uint64_t>(records_.size()));
  append(out, crc32_of(records_));
  return out + records_;
}

CheckpointReader::CheckpointReader(std::string_view records, std::string origin, std::string_view section)
    : records_(records), origin_(std::move(origin)), path_(section.empty() ? "" : fmt::format("{}/", section)) {
  for (std::size_t size = 0; !at_end(); pos_ += size) {
    const Record r = peek(size);
    if (r.tag == Tag::section) CheckpointReader(r.value, origin_, path_ + printable(r.key));
  }
  pos_ = 0;
}

CheckpointReader CheckpointReader::from_file(std::string_view file, std::string origin) {
  if (!file.starts_with(magic)) throw InputError(fmt::format("{}: not a strand checkpoint", origin));
  const auto corrupt = [&](const std::string& what) {
    throw InputError(fmt::format("{}: corrupt checkpoint: {}", origin, what));
  };
  if (file.size() < header_size) corrupt(fmt::format("a header of {} bytes, not {}", file.size(), header_size));
  std::size_t at = magic.size();
  const auto version = load<std::uint32_t>(file, at);
  at += sizeof version;
  if (version != format_version)
    throw InputError(
        fmt::format("{}: a checkpoint of format {}, this strand reads format {}", origin, version, format_version));
  const auto length = load<std::uint64_t>(file, at);
  at += sizeof length;
  const auto crc = load<std::uint32_t>(file, at);
  const std::string_view payload = file.substr(header_size);
  if (length != payload.size())
    corrupt(fmt::format("the header gives {} payload bytes, the file has {}", length, payload.size()));
  if (crc32_of(payload) != crc) corrupt("the payload's crc32 differs from the header's");
  return CheckpointReader(payload, std::move(origin));
}

std::string CheckpointReader::within() const {
  return path_.empty() ? "" : fmt::format(" in '{}'", path_.substr(0, path_.size() - 1));
}

void CheckpointReader::corrupt(std::string_view what) const {
  throw InputError(fmt::format("{}: corrupt checkpoint: {}", origin_, what));
}

CheckpointReader::Record CheckpointReader::peek(std::size_t& size) const {
  const std::string_view rest = records();
  std::size_t at = 0;
  const auto need = [&](std::uint64_t n, const char* what) {  // (no sum here can overflow)
    if (n > rest.size() - at) corrupt(fmt::format("{} cut short{}", what, within()));
  };
  need(2, "a record's header");
  Record r;
  const auto tag = load<std::uint8_t>(rest, at);
  if (tag < static_cast<std::uint8_t>(Tag::real) || tag > static_cast<std::uint8_t>(Tag::section))
    corrupt(fmt::format("a record of unknown type {}{}", tag, within()));
  r.tag = static_cast<Tag>(tag);
  const auto key_size = load<std::uint8_t>(rest, at + 1);
  at += 2;
  need(key_size, "a record's key");
  r.key = rest.substr(at, key_size);
  at += key_size;
  need(sizeof(std::uint64_t), "a record's length");
  const auto value_size = load<std::uint64_t>(rest, at);
  at += sizeof value_size;
  need(value_size, "a record's value");
  r.value = rest.substr(at, value_size);
  size = at + value_size;
  const bool scalar = r.tag == Tag::real || r.tag == Tag::integer;
  const std::size_t unit = r.tag == Tag::reals ? sizeof(double) : r.tag == Tag::complexes ? 2 * sizeof(double) : 1;
  if (scalar ? value_size != 8 : value_size % unit != 0)
    corrupt(fmt::format("'{}{}', {}, of {} bytes", path_, printable(r.key), name_of(r.tag), value_size));
  return r;
}

CheckpointReader::Record CheckpointReader::next(std::string_view key, Tag tag) {
  if (at_end()) corrupt(fmt::format("'{}{}' missing (the records end before it)", path_, key));
  std::size_t size = 0;
  const Record r = peek(size);
  if (r.key != key || r.tag != tag)
    corrupt(
        fmt::format("expected '{}{}', {}, found '{}', {}", path_, key, name_of(tag), printable(r.key), name_of(r.tag)));
  pos_ += size;
  return r;
}

double CheckpointReader::get_real(std::string_view key) { return load<double>(next(key, Tag::real).value, 0); }

std::int64_t CheckpointReader::get_integer(std::string_view key) {
  return load<std::int64_t>(next(key, Tag::integer).value, 0);
}

Eigen::ArrayXd CheckpointReader::get_reals(std::string_view key) {
  const std::string_view v = next(key, Tag::reals).value;
  Eigen::ArrayXd a(static_cast<Eigen::Index>(v.size() / sizeof(double)));
  if (!v.empty()) std::memcpy(static_cast<void*>(a.data()), v.data(), v.size());
  return a;
}

Eigen::ArrayXcd CheckpointReader::get_complexes(std::string_view key) {
  const std::string_view v = next(key, Tag::complexes).value;
  Eigen::ArrayXcd a(static_cast<Eigen::Index>(v.size() / sizeof(std::complex<double>)));
  if (!v.empty()) std::memcpy(static_cast<void*>(a.data()), v.data(), v.size());
  return a;
}

std::string CheckpointReader::get_text(std::string_view key) { return std::string(next(key, Tag::text).value); }

CheckpointReader CheckpointReader::section(std::string_view key) {
  return CheckpointReader(next(key, Tag::section).value, origin_, path_ + std::string(key));
}

void CheckpointReader::finish() const {
  if (at_end()) return;
  std::size_t size = 0;
  corrupt(fmt::format("'{}{}' after the last record", path_, printable(peek(size).key)));
}

}  // namespace strand
