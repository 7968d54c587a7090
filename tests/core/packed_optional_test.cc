// dtg::PackedOptional (dtg/packed_optional.h): an optional number in the room of the number, read
// as std::optional; absent is NaN (or the lowest long), so a NaN stored is absent.
#include "dtg/packed_optional.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "dtg/calibration.h"

namespace dtg {
namespace {

TEST(PackedOptional, ReadsAsAnOptional) {
  PackedOptional<double> v;
  EXPECT_FALSE(v.has_value());
  EXPECT_FALSE(v);
  EXPECT_EQ(v.value_or(3.0), 3.0);
  EXPECT_THROW(v.value(), std::bad_optional_access);
  v = 2.5;
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, 2.5);
  EXPECT_EQ(v.value(), 2.5);
  EXPECT_EQ(v.value_or(3.0), 2.5);
  *v *= 2;
  EXPECT_EQ(*v, 5.0);
  v = std::nullopt;
  EXPECT_FALSE(v);
  v = 1;  // from an int
  EXPECT_EQ(*v, 1.0);
  v.reset();
  EXPECT_FALSE(v);
  EXPECT_EQ(v.emplace(4.0), 4.0);
  EXPECT_TRUE(v);
}

TEST(PackedOptional, ANanIsAbsent) {
  PackedOptional<double> v = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(v);
  PackedOptional<Eigen::Vector2d> w = Eigen::Vector2d(std::nan(""), 1.0);
  EXPECT_FALSE(w);
  // Every other value is present, the extremes and 0 included.
  EXPECT_TRUE(PackedOptional<double>(0.0));
  EXPECT_TRUE(PackedOptional<double>(-std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(PackedOptional<double>(std::numeric_limits<double>::denorm_min()));
  EXPECT_TRUE(PackedOptional<long>(0));
  EXPECT_TRUE(PackedOptional<long>(std::numeric_limits<long>::max()));
  EXPECT_FALSE(PackedOptional<long>());
}

TEST(PackedOptional, ConvertsToAndFromStdOptional) {
  const std::optional<double> none, two = 2.0;
  const PackedOptional<double> a = none, b = two;
  EXPECT_FALSE(a);
  EXPECT_EQ(*b, 2.0);
  const std::optional<double> back_a = a, back_b = b;
  EXPECT_EQ(back_a, std::nullopt);
  EXPECT_EQ(back_b, 2.0);
  // Compared either side as optionals compare: absent equals absent, not a value.
  EXPECT_TRUE(a == none);
  EXPECT_TRUE(none == a);
  EXPECT_FALSE(a == two);
  EXPECT_FALSE(two == a);
  EXPECT_TRUE(b == two);
  EXPECT_TRUE(b != none);
  EXPECT_TRUE(a == std::nullopt);
  EXPECT_TRUE(b != std::nullopt);
  EXPECT_EQ(PackedOptional<double>(), PackedOptional<double>());
  EXPECT_NE(PackedOptional<double>(1.0), PackedOptional<double>());
}

TEST(PackedOptional, VectorsAndCounts) {
  PackedOptional<Eigen::Vector2d> s;
  EXPECT_FALSE(s);
  s = Eigen::Vector2d(1.0, 2.0);
  EXPECT_EQ((*s)(1), 2.0);
  s = Eigen::Vector2d(3.0, 4.0).cwiseAbs2();  // from an expression
  EXPECT_EQ(s->x(), 9.0);
  (*s)(0) = 0.5;
  EXPECT_EQ(s->x(), 0.5);
  PackedOptional<long> n = 6000L;
  EXPECT_EQ(*n, 6000);
  n = std::nullopt;
  EXPECT_FALSE(n);
}

TEST(PackedOptional, TakesTheRoomOfItsNumber) {
  EXPECT_EQ(sizeof(PackedOptional<double>), sizeof(double));
  EXPECT_EQ(sizeof(PackedOptional<long>), sizeof(long));
  EXPECT_EQ(sizeof(PackedOptional<Eigen::Vector2d>), sizeof(Eigen::Vector2d));
  // What a result holds per row and per start (docs/benchmarks.md, "Memory of solve").
  EXPECT_LE(sizeof(RowResidual), 112u);
  EXPECT_LE(sizeof(Estimate), 80u);
}

}  // namespace
}  // namespace dtg
