#pragma once
// Just enough of the Arduino core for the sketch's pins.hpp to compile on the host (the Mega's A0).
#include <stdint.h>
static const uint8_t A0 = 54;
