// TLS for the command socket (server/net only): Beast's ssl_stream over Debian's OpenSSL, and the
// two kinds of stream a connection runs on. Included by the connection and the viewers alone.
#pragma once

// clang-format off
#include "server/net/beast.h"
#include <boost/asio/ssl.hpp>
#include <boost/beast/ssl.hpp>
// clang-format on

namespace pushbench::server {

using PlainStream = boost::beast::tcp_stream;
using TlsStream = boost::beast::ssl_stream<boost::beast::tcp_stream>;

}  // namespace pushbench::server
