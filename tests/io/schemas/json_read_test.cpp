// field<V>: an integral field is read only where the number is an integer its type
// holds (converting any other number is undefined behaviour).

#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <loom/core/error.h>
#include <loom/io/schemas/json_read.h>

namespace loom::io {
namespace {

nlohmann::json doc(const std::string& value) {
    return nlohmann::json::parse("{\"n\": " + value + "}");
}

}  // namespace

TEST(JsonRead, IntegerFieldsHoldTheirNumbersOrAreErrors) {
    EXPECT_EQ(field<int>(doc("-7"), "n", "t"), -7);
    EXPECT_EQ(field<int>(doc("360.0"), "n", "t"), 360);  // an integral float
    EXPECT_EQ(field<int>(doc("2147483647"), "n", "t"), 2147483647);
    EXPECT_EQ(field<long long>(doc("-9223372036854775808"), "n", "t"),
              std::numeric_limits<long long>::min());
    EXPECT_EQ(field<std::uint64_t>(doc("18446744073709551615"), "n", "t"),
              std::numeric_limits<std::uint64_t>::max());
    for (const char* bad : {"2147483648", "-2147483649", "360.5", "4.18e20"})
        EXPECT_THROW(field<int>(doc(bad), "n", "t"), Error) << bad;
    EXPECT_THROW(field<std::uint64_t>(doc("-1"), "n", "t"), Error);
    EXPECT_THROW(field<std::uint64_t>(doc("1.8446744073709552e19"), "n", "t"), Error);
    EXPECT_THROW(field<int>(doc("\"5\""), "n", "t"), Error);  // a string: the wrong type
    try {
        field<int>(doc("1e10"), "n", "here");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "field 'n' must be an integer in [-2147483648, 2147483647]");
        EXPECT_EQ(e.where(), "here");
    }
}

}  // namespace loom::io
