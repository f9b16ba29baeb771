#include "output/json_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dem {

namespace {

void append_double(std::string& out, double d) {
  if (!std::isfinite(d)) {
    out += "null";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::general, 17);
  const std::string_view text(buf, static_cast<std::size_t>(res.ptr - buf));
  out += text;
  // Keep doubles recognisable as such: 1.0 must not read back as the integer 1.
  if (text.find_first_of(".e") == std::string_view::npos) out += ".0";
}

void append_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;  // UTF-8 passes through unchanged
        }
    }
  }
  out += '"';
}

void newline(std::string& out, int indent, int depth) {
  if (indent < 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(depth), ' ');
}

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

void JsonValue::throw_out_of_range() {
  throw std::out_of_range("JsonValue: unsigned integer does not fit in int64");
}

JsonValue& JsonValue::operator[](std::string_view key) {
  if (is_null()) v_ = Object{};
  if (!is_object()) throw std::logic_error("JsonValue: operator[] on a non-object");
  Object& members = std::get<Object>(v_);
  for (auto& [k, v] : members)
    if (k == key) return v;
  return members.emplace_back(std::string(key), JsonValue()).second;
}

const JsonValue* JsonValue::find(std::string_view key) const {
  if (!is_object()) return nullptr;
  for (const auto& [k, v] : std::get<Object>(v_))
    if (k == key) return &v;
  return nullptr;
}

void JsonValue::push_back(JsonValue value) {
  if (is_null()) v_ = Array{};
  if (!is_array()) throw std::logic_error("JsonValue: push_back on a non-array");
  std::get<Array>(v_).push_back(std::move(value));
}

const JsonValue::Object& JsonValue::as_object() const {
  if (!is_object()) throw std::logic_error("JsonValue: not an object");
  return std::get<Object>(v_);
}

const JsonValue* json_at(const JsonValue& j, std::initializer_list<std::string_view> path) {
  const JsonValue* v = &j;
  for (std::string_view k : path) {
    if (!v || !v->is_object()) return nullptr;
    v = v->find(k);
  }
  return v;
}

std::optional<double> JsonValue::number() const {
  if (const auto* i = std::get_if<std::int64_t>(&v_)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v_)) return *d;
  return std::nullopt;
}

const JsonValue::Array& JsonValue::as_array() const {
  if (!is_array()) throw std::logic_error("JsonValue: not an array");
  return std::get<Array>(v_);
}

std::string JsonValue::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

void JsonValue::dump_to(std::string& out, int indent, int depth) const {
  if (std::holds_alternative<std::nullptr_t>(v_)) {
    out += "null";
  } else if (const bool* b = std::get_if<bool>(&v_)) {
    out += *b ? "true" : "false";
  } else if (const std::int64_t* i = std::get_if<std::int64_t>(&v_)) {
    out += std::to_string(*i);
  } else if (const double* d = std::get_if<double>(&v_)) {
    append_double(out, *d);
  } else if (const std::string* s = std::get_if<std::string>(&v_)) {
    append_string(out, *s);
  } else if (const Raw* r = std::get_if<Raw>(&v_)) {
    out += r->json;
  } else if (const Array* a = std::get_if<Array>(&v_)) {
    out += '[';
    for (std::size_t n = 0; n < a->size(); ++n) {
      if (n > 0) out += ',';
      newline(out, indent, depth + 1);
      (*a)[n].dump_to(out, indent, depth + 1);
    }
    if (!a->empty()) newline(out, indent, depth);
    out += ']';
  } else {
    const Object& o = std::get<Object>(v_);
    out += '{';
    for (std::size_t n = 0; n < o.size(); ++n) {
      if (n > 0) out += ',';
      newline(out, indent, depth + 1);
      append_string(out, o[n].first);
      out += indent < 0 ? ":" : ": ";
      o[n].second.dump_to(out, indent, depth + 1);
    }
    if (!o.empty()) newline(out, indent, depth);
    out += '}';
  }
}

void write_json_file_atomically(const std::string& path, const JsonValue& value) {
  write_text_file_atomically(path, value.dump() + '\n');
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
