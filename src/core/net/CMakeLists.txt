# net/: the wire: one table of message types, the framing and incremental
# decoder, the payloads, the hello, TLS (TlsContext, Stream.h), Connection
# (one peer) and Server (an Asio acceptor and its sessions). It takes tokens, endpoints and limits as typed
# values and never reads the config or the environment (docs/protocol.md).
# may include: base perf
target_sources(aura PRIVATE
  MessageTable.cpp Framing.cpp MessageBodies.cpp Hello.cpp Connection.cpp TcpInfo.cpp Listener.cpp Server.cpp ServerSession.cpp ServerSessionTimers.cpp TlsContext.cpp)
