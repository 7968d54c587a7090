#include <gtest/gtest.h>
#include "dtg/measurements.h"
TEST(Io, Todo) {}
