#include "output/json.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dem {

namespace {

// Reads errno first (building strings could change it), closes fd if open, removes the
// temporary and throws.
[[noreturn]] void fail_tmp(const char* verb, const std::string& path, int fd = -1) {
  const int err = errno;
  if (fd >= 0) ::close(fd);
  const std::string tmp = path + ".tmp";
  ::unlink(tmp.c_str());
  throw std::runtime_error(std::string("cannot ") + verb + " '" + tmp + "' (writing '" + path +
                           "'): " + std::strerror(err));
}

}  // namespace

const JsonValue* json_find(const JsonValue& j, std::string_view key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

const JsonValue* json_at(const JsonValue& j, std::initializer_list<std::string_view> path) {
  const JsonValue* v = &j;
  for (std::string_view k : path)
    if (!(v = json_find(*v, k))) return nullptr;
  return v;
}

std::optional<double> json_number(const JsonValue& j) {
  if (!j.is_number()) return std::nullopt;
  return j.get<double>();
}

const std::string* json_string(const JsonValue& j) { return j.get_ptr<const std::string*>(); }

std::string json_text(const JsonValue& j, int indent) {
  return j.dump(indent, ' ', false, JsonValue::error_handler_t::replace);
}

JsonValue parse_json(std::string_view text) {
  try {
    return JsonValue::parse(text);
  } catch (const JsonValue::parse_error& e) {
    // e.byte: the 1-based position of the last byte read.
    throw std::runtime_error("JSON: malformed at byte " + std::to_string(e.byte) + " (" + e.what() +
                             ")");
  }
}

JsonValue read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return parse_json(text.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void write_json_file_atomically(const std::string& path, const JsonValue& value) {
  write_text_file_atomically(path, json_text(value) + '\n');
}

void write_text_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_tmp("create", path);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_tmp("write", path, fd);
    done += static_cast<std::size_t>(n);
  }
  // fsync before rename: otherwise a crash can leave the new name on an empty file.
  if (::fsync(fd) != 0) fail_tmp("sync", path, fd);
  if (::close(fd) != 0) fail_tmp("close", path);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail_tmp("rename", path);
}

}  // namespace dem
