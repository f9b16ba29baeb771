// output/json.hpp: what the engine writes reads back to the same value (dumped again byte
// for byte), and malformed text names where it went wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "output/json.hpp"

namespace dem {
namespace {

TEST(JsonReader, ReadsBackWhatTheWriterWrites) {
  JsonValue v = JsonValue::object();
  v["status"] = "finished";
  v["n_particles"] = 885;
  v["wall_time_s"] = 0.1 + 0.2;  // 17 digits, read back bit for bit
  v["tiny"] = -1.25e-300;
  v["ok"] = true;
  v["nothing"] = JsonValue();
  v["quote \"and\\ tab\t"] = "line\nbreak\x01";
  JsonValue results = JsonValue::object();
  results["dilation_gradient"]["slope"] = 0.612;
  JsonValue list = JsonValue::array();
  list.push_back(1);
  list.push_back(JsonValue::object());
  list.push_back(JsonValue::array());
  results["list"] = list;
  v["results"] = results;
  for (const int indent : {2, -1}) {
    const JsonValue back = parse_json(json_text(v, indent));
    EXPECT_EQ(json_text(back), json_text(v));
    EXPECT_EQ(*json_number(*json_at(back, {"wall_time_s"})), 0.1 + 0.2);
    EXPECT_EQ(*json_number(*json_at(back, {"results", "dilation_gradient", "slope"})), 0.612);
    EXPECT_EQ(*json_string(*json_at(back, {"status"})), "finished");
  }
}

TEST(JsonReader, MalformedTextNamesTheOffset) {
  for (const char* bad : {"{\"a\": }", "{\"a\" 1}", "[1, 2", "\"open", "{} x", "nul", "1.2.3"}) {
    try {
      parse_json(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("at byte"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace dem
