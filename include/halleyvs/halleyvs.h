/**
 * @file halleyvs.h
 * @brief Umbrella header of halleyvs: second-order (Halley) image-based visual servoing on ViSP.
 */
#pragma once

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>
#include <halleyvs/version.h>
