#include "apscr/behaviors/safety_supervisor.hpp"

#include <gtest/gtest.h>
