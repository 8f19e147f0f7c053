#include "fitting/openpose.h"
#include <gtest/gtest.h>
