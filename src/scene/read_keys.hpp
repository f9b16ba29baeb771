// Reading a table's keys by its schema (scene_schema.hpp): each key that applies is read into
// its field with the TableReader check of its type. Internal to scene loading (load_scene.cpp).
#pragma once

#include <climits>
#include <string_view>
#include <type_traits>

#include "scene/scene_schema.hpp"
#include "scene/table_reader.hpp"

namespace dem::scene_detail {

// GCC 12 at -O2 follows the visit of a key's member pointer into the std::string alternative
// also for tables without a string field and warns of a read outside the object there, a
// branch that never runs (the variant holds the field's own type).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// The field values of a table that sets no key.
template <class S>
const S& defaults() {
  static const S d{};
  return d;
}

template <class S>
void read_key(TableReader& r, S& s, const scene_schema::Key<S>& key) {
  if (key.required && !r.has(key.name)) r.fail(key.name, key.required, "no value");
  std::visit(
      [&](auto member) {
        auto& out = s.*member;
        using T = std::remove_reference_t<decltype(out)>;
        if constexpr (std::is_same_v<T, double>) {
          r.number(key.name, out, key.range);
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          r.optional_number(key.name, out, key.range);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          r.integer(key.name, out, key.min, key.max);
        } else if constexpr (std::is_same_v<T, int>) {  // an int field needs its own max
          std::int64_t value = out;
          r.integer(key.name, value, key.min, key.max < INT_MAX ? key.max : INT_MAX);
          out = static_cast<int>(value);
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          r.seed(key.name, out);
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (key.choices.empty())
            r.name(key.name, out);
          else if ((defaults<S>().*member).empty())  // a choice without a default
            r.optional_choice(key.name, out, key.choices.values);
          else
            r.choice(key.name, out, key.choices.values);
        } else if constexpr (std::is_same_v<T, bool>) {
          r.boolean(key.name, out);
        } else if constexpr (std::is_same_v<T, Vec3d>) {
          r.vector(key.name, out);
        } else if constexpr (std::is_same_v<T, std::array<bool, 3>>) {
          r.flags(key.name, out);
        } else {
          static_assert(std::is_same_v<T, std::array<int, 3>>);
          r.counts(key.name, out);
        }
      },
      key.field);
}

// The schema's keys that apply in `context`, in their order; a key declared for several
// contexts is read once.
template <class S>
void read_keys(TableReader& r, S& s, const scene_schema::TableSchema<S>& schema,
               const scene_schema::Context& context = {}) {
  for (const scene_schema::Key<S>& key : schema.keys)
    if (scene_schema::applies(key.applies, context)) read_key(r, s, key);
}

// The one key `name` of the schema (the first declaration), whatever the context: a key that
// decides the context of the others (wall.type).
template <class S>
void read_key(TableReader& r, S& s, const scene_schema::TableSchema<S>& schema,
              std::string_view name) {
  for (const scene_schema::Key<S>& key : schema.keys)
    if (key.name == name) return read_key(r, s, key);
}

#pragma GCC diagnostic pop

}  // namespace dem::scene_detail
