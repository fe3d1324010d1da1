// The windowed mode (--window): a GLFW window with a free camera over a crowd. Built only
// when GLFW is found; otherwise runWindow says so and returns 2.
#pragma once
#include "pictures.hpp"

int runWindow(const PictureJob& job);
