// What both WebSocket sessions (/ws and the Foxglove protocol) set before they accept the
// upgrade, so that the two time out, cap messages and answer alike.
#pragma once

#include <utility>

#include "net.hpp"

namespace irpos::dashboard {

// Hands the connection from the HTTP session's timer to Beast's WebSocket timeouts (handshake
// within the write timeout, then idle with pings, so a client that stops answering is closed),
// caps a message from the client at ws_message_limit, and names the server in the handshake's
// response; `decorate(websocket::response_type&)` adds the session's own fields.
template <class WebSocket, class Decorate>
void prepareAccept(WebSocket& ws, const DashboardOptions& options, Decorate decorate) {
  beast::get_lowest_layer(ws).expires_never();
  websocket::stream_base::timeout timeouts{};
  timeouts.handshake_timeout = options.write_timeout;
  timeouts.idle_timeout = options.idle_timeout;
  timeouts.keep_alive_pings = true;
  ws.set_option(timeouts);
  ws.set_option(websocket::stream_base::decorator(
      [decorate = std::move(decorate)](websocket::response_type& res) {
        res.set(http::field::server, "irpos-dashboard");
        decorate(res);
      }));
  ws.read_message_max(options.ws_message_limit);
}

}  // namespace irpos::dashboard
