// Physical limits shared by the readers of different files: a scene's table and the strategy
// rows recorded on it must agree on how far anything can be.
#pragma once

namespace pushbench {

constexpr double kMinTableSide = 0.2;   // m
constexpr double kMaxTableSide = 10.0;  // m
/// No push on a table can move the robot or the object, or start, farther apart than this (m).
constexpr double kMaxTableDiagonal = 14.15;  // sqrt(2) x kMaxTableSide, rounded up

}  // namespace pushbench
