# net/: the wire: message framing and payloads, the incremental decoder,
# Connection (one peer, with the hello) and Server (an Asio acceptor). It
# takes tokens, endpoints and limits as typed values and never reads the
# config or the environment (docs/protocol.md).
# may include: base perf
target_sources(aura PRIVATE Message.cpp Connection.cpp Server.cpp)
