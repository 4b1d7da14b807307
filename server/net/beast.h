// Boost.Beast and Asio, in the order Boost 1.74 needs under C++20: its asio/awaitable.hpp uses
// std::exchange without including <utility>. Include this instead of the Boost headers.
#pragma once

// clang-format off
#include <utility>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
// clang-format on
