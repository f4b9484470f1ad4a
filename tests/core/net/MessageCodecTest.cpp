#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "core/net/Handshake.h"
#include "core/net/Message.h"
#include "support/TestSupport.h"

namespace aura::net {

namespace {

using ::aura::test::NetErrorOf;

std::vector<std::byte> bytesOf(const std::string& s) {
  std::vector<std::byte> b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

std::vector<std::byte> pattern(std::size_t n, unsigned seed) {
  std::vector<std::byte> b(n);
  std::mt19937 rng(seed);
  for (auto& x : b) x = std::byte(rng() & 0xFF);
  return b;
}

Nonce nonceOf(unsigned seed) {
  Nonce n;
  const auto b = pattern(n.size(), seed);
  std::copy(b.begin(), b.end(), n.begin());
  return n;
}

// One message of every type, with typed payloads where the type has one.
std::vector<Message> oneOfEach() {
  return {
      Pack(Hello{kProtocolVersion, Role::Slave, "secret", "slave 2", nonceOf(1)}),
      Pack(Welcome{kProtocolVersion, Role::Ars, "aura-ars"}),
      PackText(MessageType::Refuse, "wrong session token"),
      PackText(MessageType::Error, "out of memory"),
      Message{MessageType::Bye, 0, {}},
      Pack(Register{"10.0.0.7", 7801, 3, 7802}),
      Pack(Registered{2, 4}),
      Pack(SessionTable{{{"a", 1}, {"bb", 2}, {"ccc", 65535}}, {11, 0, 65534}}),
      Message{MessageType::QueryAccessPoint, 0, {}},
      Pack(AccessPoint{{"127.0.0.1", 7800}, 4}),
      Message{MessageType::SceneUpdate, 7, pattern(100000, 1)},
      Message{MessageType::Pixels, 8, pattern(13, 2)},
      Message{MessageType::FrameDone, 0xFFFFFFFFFFFFull, {}},
      Pack(Challenge{kProtocolVersion, Role::Display, "aura-display", nonceOf(2), nonceOf(3)}),
      Pack(Proof{nonceOf(4)}),
  };
}

std::vector<std::byte> concat(const std::vector<Message>& messages) {
  std::vector<std::byte> all;
  for (const auto& m : messages) {
    const auto b = Encode(m);
    all.insert(all.end(), b.begin(), b.end());
  }
  return all;
}

// Feeds `bytes` in chunks of the sizes `chunk()` returns; collects messages
// until the end or a malformed message.
template <class Chunk>
std::vector<Message> decodeInChunks(Decoder& d, const std::vector<std::byte>& bytes, Chunk chunk) {
  std::vector<Message> out;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t n = std::min(bytes.size() - pos, chunk());
    d.Feed(std::span(bytes.data() + pos, n));
    pos += n;
    Message m;
    DecodeStatus s;
    while ((s = d.Next(m)) == DecodeStatus::Complete) out.push_back(std::move(m));
    if (s == DecodeStatus::Malformed) break;
  }
  return out;
}

void expectSame(const std::vector<Message>& a, const std::vector<Message>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].type, b[i].type) << i;
    EXPECT_EQ(a[i].frame, b[i].frame) << i;
    EXPECT_EQ(a[i].payload, b[i].payload) << i;
  }
}

TEST(MessageCodec, headerIsTwentyFourLittleEndianBytes) {
  const auto b = Encode(Message{MessageType::SceneUpdate, 0x0102030405060708ull, bytesOf("xyz")});
  const std::vector<std::byte> expected = bytesOf(std::string("AURA") + std::string("\x05\x00\x14\x00\x03\x00\x00\x00", 8) +
                                                  std::string("\x08\x07\x06\x05\x04\x03\x02\x01", 8) +
                                                  std::string("\x00\x00\x00\x00", 4) + "xyz");
  EXPECT_EQ(b, expected);
}

TEST(MessageCodec, everyMessageTypeRoundTrips) {
  const auto messages = oneOfEach();
  Decoder d(1 << 20);
  const auto all = concat(messages);
  d.Feed(all);
  std::vector<Message> out;
  Message m;
  while (d.Next(m) == DecodeStatus::Complete) out.push_back(m);
  expectSame(out, messages);
  ASSERT_EQ(out.size(), 15u);

  const Hello h = Unpack<Hello>(out[0]);
  EXPECT_EQ(h.version, kProtocolVersion);
  EXPECT_EQ(h.role, Role::Slave);
  EXPECT_EQ(h.token, "");  // the token is never written
  EXPECT_EQ(h.name, "slave 2");
  EXPECT_EQ(h.nonce, nonceOf(1));
  const Welcome w = Unpack<Welcome>(out[1]);
  EXPECT_EQ(w.role, Role::Ars);
  EXPECT_EQ(w.name, "aura-ars");
  EXPECT_EQ(UnpackText(out[2]), "wrong session token");
  EXPECT_EQ(UnpackText(out[3]), "out of memory");
  const Register r = Unpack<Register>(out[5]);
  EXPECT_EQ(r.host, "10.0.0.7");
  EXPECT_EQ(r.port, 7801);
  EXPECT_EQ(r.rankHint, 3);
  EXPECT_EQ(r.pixelPort, 7802);
  const Registered reg = Unpack<Registered>(out[6]);
  EXPECT_EQ(reg.rank, 2u);
  EXPECT_EQ(reg.worldSize, 4u);
  const SessionTable t = Unpack<SessionTable>(out[7]);
  EXPECT_EQ(t.slaves, (std::vector<Endpoint>{{"a", 1}, {"bb", 2}, {"ccc", 65535}}));
  EXPECT_EQ(t.pixelPorts, (std::vector<std::uint16_t>{11, 0, 65534}));
  const AccessPoint ap = Unpack<AccessPoint>(out[9]);
  EXPECT_EQ(ap.endpoint, (Endpoint{"127.0.0.1", 7800}));
  EXPECT_EQ(ap.worldSize, 4u);
  EXPECT_EQ(out[12].frame, 0xFFFFFFFFFFFFull);
  const Challenge c = Unpack<Challenge>(out[13]);
  EXPECT_EQ(c.role, Role::Display);
  EXPECT_EQ(c.name, "aura-display");
  EXPECT_EQ(c.nonce, nonceOf(2));
  EXPECT_EQ(c.proof, nonceOf(3));
  EXPECT_EQ(Unpack<Proof>(out[14]).proof, nonceOf(4));
}

TEST(MessageCodec, byteAtATimeAndRandomChunksDecodeTheSame) {
  const auto messages = oneOfEach();
  const auto all = concat(messages);
  Decoder whole(1 << 20);
  const auto reference = decodeInChunks(whole, all, [&] { return all.size(); });
  expectSame(reference, messages);

  Decoder single(1 << 20);
  expectSame(decodeInChunks(single, all, [] { return std::size_t(1); }), reference);
  for (unsigned seed : {1u, 2u, 3u, 17u, 4242u}) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> size(1, 40000);
    Decoder d(1 << 20);
    expectSame(decodeInChunks(d, all, [&] { return size(rng); }), reference);
    EXPECT_FALSE(d.InProgress()) << seed;
  }
}

TEST(MessageCodec, truncatedInputStaysNeedMore) {
  const Message m{MessageType::SceneUpdate, 3, pattern(50, 3)};
  const auto b = Encode(m);
  for (std::size_t n = 0; n < b.size(); ++n) {
    Decoder d(1024);
    d.Feed(std::span(b.data(), n));
    Message out;
    EXPECT_EQ(d.Next(out), DecodeStatus::NeedMore) << n;
    EXPECT_EQ(d.PartialBytes(), n);
    EXPECT_EQ(d.PartialTotal(), n >= kHeaderSize ? b.size() : 0u) << n;
    EXPECT_EQ(d.PartialTypeName(), n >= 8 ? "SceneUpdate" : "") << n;
  }
}

struct BadHeader {
  const char* name;
  std::size_t offset;  // header byte to overwrite
  std::string bytes;
  MalformedReason reason;
  const char* error;
  const char* typeName;
};

TEST(MessageCodec, malformedHeadersAreRejectedWithTheReason) {
  const BadHeader cases[] = {
      {"magic", 0, "GET ", MalformedReason::BadMagic, "bad magic 0x20544547 (expected 0x41525541, \"AURA\")", ""},
      {"version", 4, std::string("\x02\x00", 2), MalformedReason::BadVersion,
       "unsupported protocol version 2 (this side speaks 5)", ""},
      {"type", 6, std::string("\x39\x00", 2), MalformedReason::UnknownType, "unknown message type 57", ""},
      {"zero type", 6, std::string("\x00\x00", 2), MalformedReason::UnknownType, "unknown message type 0", ""},
      {"size", 8, std::string("\xD0\x07\x00\x00", 4), MalformedReason::Oversized,
       "payload of 2000 bytes exceeds the limit of 1024 bytes", "SceneUpdate"},
      {"reserved", 20, std::string("\x01\x00\x00\x00", 4), MalformedReason::BadReserved,
       "reserved header field is 0x00000001 (expected 0)", "SceneUpdate"},
  };
  for (const auto& c : cases) {
    auto b = Encode(Message{MessageType::SceneUpdate, 0, pattern(10, 4)});
    std::memcpy(b.data() + c.offset, c.bytes.data(), c.bytes.size());
    // The whole buffer at once, and byte by byte: the same verdict, reached
    // as soon as the bad field is complete.
    for (bool oneByOne : {false, true}) {
      Decoder d(1024);
      Message m;
      DecodeStatus s = DecodeStatus::NeedMore;
      std::size_t fed = 0;
      while (fed < b.size() && s == DecodeStatus::NeedMore) {
        const std::size_t n = oneByOne ? 1 : b.size();
        d.Feed(std::span(b.data() + fed, n));
        fed += n;
        s = d.Next(m);
      }
      EXPECT_EQ(s, DecodeStatus::Malformed) << c.name;
      EXPECT_EQ(d.Reason(), c.reason) << c.name;
      EXPECT_EQ(d.Error(), c.error) << c.name;
      EXPECT_EQ(d.PartialTypeName(), c.typeName) << c.name;
      if (oneByOne) {
        EXPECT_EQ(fed, c.offset + c.bytes.size()) << c.name;
      }
    }
  }
}

// A Heartbeat is empty whatever the receiver's limit: a payload is refused
// from the header alone, before any of it is buffered.
TEST(MessageCodec, aHeartbeatIsEmptyAndOneWithAPayloadIsMalformed) {
  Decoder d(1024);
  d.Feed(Encode(Message{MessageType::Heartbeat, 0, {}}));
  Message m;
  ASSERT_EQ(d.Next(m), DecodeStatus::Complete);
  EXPECT_EQ(m.type, MessageType::Heartbeat);
  EXPECT_EQ(TypeName(MessageType::Heartbeat), "Heartbeat");
  EXPECT_EQ(TypePayloadLimit(std::uint16_t(MessageType::Heartbeat)), 0u);
  d.Feed(Encode(Message{MessageType::Heartbeat, 0, pattern(1, 3)}));
  EXPECT_EQ(d.Next(m), DecodeStatus::Malformed);
  EXPECT_EQ(d.Reason(), MalformedReason::Oversized);
  EXPECT_EQ(d.Error(), "payload of 1 bytes exceeds the limit of 0 bytes");
  EXPECT_EQ(d.PartialTypeName(), "Heartbeat");
}

TEST(MessageCodec, payloadAtTheLimitIsTakenAndOneByteOverIsNot) {
  for (std::size_t size : {std::size_t(1024), std::size_t(1025)}) {
    Decoder d(1024);
    d.Feed(Encode(Message{MessageType::SceneUpdate, 0, pattern(size, 6)}));
    Message m;
    if (size == 1024) {
      ASSERT_EQ(d.Next(m), DecodeStatus::Complete);
      EXPECT_EQ(m.payload.size(), 1024u);
    } else {
      ASSERT_EQ(d.Next(m), DecodeStatus::Malformed);
      EXPECT_EQ(d.Error(), "payload of 1025 bytes exceeds the limit of 1024 bytes");
    }
  }
}

TEST(MessageCodec, aHeaderAloneDoesNotAllocateTheDeclaredPayload) {
  // A 40 MiB SceneUpdate, under a 64 MiB limit, of which only the header
  // and 100 bytes arrive: what is held follows those bytes.
  constexpr std::size_t kDeclared = std::size_t(40) << 20;
  Message big{MessageType::SceneUpdate, 0, {}};
  auto header = EncodeHeader(big);
  const auto size = std::uint32_t(kDeclared);
  std::memcpy(header.data() + 8, &size, 4);
  Decoder d(std::size_t(64) << 20);
  d.Feed(header);
  d.Feed(pattern(100, 7));
  Message m;
  EXPECT_EQ(d.Next(m), DecodeStatus::NeedMore);
  EXPECT_EQ(d.PartialBytes(), kHeaderSize + 100);
  EXPECT_EQ(d.PartialTotal(), kHeaderSize + kDeclared);
  EXPECT_LT(d.BufferedCapacity(), std::size_t(1) << 20);
  // Fed the rest, in pieces, it still decodes whole.
  const auto rest = pattern(kDeclared - 100, 8);
  for (std::size_t at = 0; at < rest.size(); at += 1 << 20)
    d.Feed(std::span(rest.data() + at, std::min<std::size_t>(1 << 20, rest.size() - at)));
  ASSERT_EQ(d.Next(m), DecodeStatus::Complete);
  EXPECT_EQ(m.payload.size(), kDeclared);
  EXPECT_TRUE(std::equal(rest.begin(), rest.end(), m.payload.begin() + 100));
}

TEST(MessageCodec, malformedIsFinal) {
  Decoder d(1024);
  d.Feed(bytesOf("AURB"));
  Message m;
  EXPECT_EQ(d.Next(m), DecodeStatus::Malformed);
  d.Feed(Encode(Message{MessageType::Bye, 0, {}}));
  EXPECT_EQ(d.Next(m), DecodeStatus::Malformed);
  EXPECT_EQ(d.Error(), "bad magic 0x42525541 (expected 0x41525541, \"AURA\")");
}

TEST(MessageCodec, aRaisedLimitAppliesToBytesAlreadyBuffered) {
  // After the hello the limit grows; the next message may already be buffered.
  auto all = Encode(Pack(Hello{}));
  const auto big = Encode(Message{MessageType::SceneUpdate, 1, pattern(kMaxHandshakeBytes + 1, 5)});
  all.insert(all.end(), big.begin(), big.end());
  Decoder d(kMaxHandshakeBytes);
  d.Feed(all);
  Message m;
  ASSERT_EQ(d.Next(m), DecodeStatus::Complete);
  EXPECT_EQ(m.type, MessageType::Hello);
  d.SetMaxPayload(1 << 20);
  ASSERT_EQ(d.Next(m), DecodeStatus::Complete);
  EXPECT_EQ(m.payload.size(), kMaxHandshakeBytes + 1);
}

TEST(MessageCodec, badPayloadsNameTheMessageAndField) {
  Message truncated = Pack(Registered{1, 4});
  truncated.payload.resize(6);
  EXPECT_THROW(
      {
        try {
          Unpack<Registered>(truncated);
        } catch (const DecodeError& e) {
          EXPECT_STREQ(e.what(), "Registered message: world size: truncated (need 4 bytes, 2 left)");
          throw;
        }
      },
      DecodeError);

  const auto what = [](auto f) {
    try {
      f();
    } catch (const DecodeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(what([] { Unpack<Registered>(PackText(MessageType::Refuse, "no")); }), "expected Registered, got Refuse");
  Message badRole = Pack(Hello{});
  badRole.payload[2] = std::byte{9};
  EXPECT_EQ(what([&] { Unpack<Hello>(badRole); }), "Hello message: role: unknown value 9");
  Message trailing = Pack(Register{"h", 1, -1});
  trailing.payload.push_back(std::byte{0});
  trailing.payload.push_back(std::byte{0});
  EXPECT_EQ(what([&] { Unpack<Register>(trailing); }), "Register message: 2 unexpected bytes at the end");
  EXPECT_EQ(what([] { Unpack<Register>(Pack(Register{"h", 0, -1})); }), "Register message: port: 0 is not a port");
  EXPECT_EQ(what([] { Unpack<Register>(Pack(Register{"h", 1, -2})); }),
            "Register message: rank hint: -2 (expected -1 for none, or a rank)");
  EXPECT_EQ(what([] { Unpack<Registered>(Pack(Registered{4, 4})); }),
            "Registered message: rank 4 is not below the world size 4");
  // A Register may leave its host empty (the ARS takes the source address);
  // a table or an access point may not.
  EXPECT_EQ(Unpack<Register>(Pack(Register{"", 1, -1})).host, "");
  EXPECT_EQ(what([] { Unpack<AccessPoint>(Pack(AccessPoint{{"", 1}, 1})); }), "AccessPoint message: host: empty");
  Message hugeTable = Pack(SessionTable{{{"a", 1}}, {}});
  hugeTable.payload[3] = std::byte{0x7F};
  EXPECT_EQ(what([&] { Unpack<SessionTable>(hugeTable); }),
            "SessionTable message: world size: 2130706433 does not match the payload");
}

// The accepting side's checks, each with its exact refusal.
TEST(MessageCodec, helloCheckNamesTheReason) {
  const Hello self{kProtocolVersion, Role::Slave, "t", "s"};
  const auto refusal = [&](const std::vector<Role>& accepts, const Message& m) {
    HelloAcceptor acceptor(self, accepts);
    const HelloAcceptor::Step step = acceptor.Next(m);
    return step.refusal.value_or("(accepted)");
  };
  const std::vector<Role> masterOnly{Role::Master}, two{Role::Master, Role::Slave};
  EXPECT_EQ(refusal(two, Pack(Hello{kProtocolVersion, Role::Display, "t", "d"})),
            "role display is not accepted here (accepted: master, slave)");
  // Another version's Hello is not read past its role.
  Message v2 = Pack(Hello{2, Role::Master, "", "m"});
  v2.payload.resize(7);
  EXPECT_EQ(refusal(two, v2), "unsupported protocol version 2 (this side speaks 5)");
  EXPECT_EQ(refusal(two, Pack(Register{"h", 1, -1})), "expected Hello, got Register");
  EXPECT_EQ(refusal(two, Message{MessageType::Hello, 0, bytesOf("x")}),
            "malformed Hello message: version: truncated (need 2 bytes, 1 left)");
  EXPECT_EQ(refusal(masterOnly, Pack(Proof{})), "expected Hello, got Proof");
  EXPECT_EQ(refusal(masterOnly, Pack(Hello{kProtocolVersion, Role::Master, "t", "m"})), "(accepted)");
}

// Both sides prove the token; the token itself is in no message.
TEST(MessageCodec, theHelloProvesTheTokenBothWaysWithoutSendingIt) {
  const Hello acceptorSelf{kProtocolVersion, Role::Slave, "s3cret-token", "slave 0"};
  for (const std::string& token : {std::string("s3cret-token"), std::string("wrong"), std::string()}) {
    HelloAcceptor acceptor(acceptorSelf, {Role::Master});
    HelloConnector connector(Hello{kProtocolVersion, Role::Master, token, "master"});
    std::vector<Message> wire{connector.HelloMessage()};
    const HelloAcceptor::Step challenge = acceptor.Next(wire.back());
    ASSERT_TRUE(challenge.reply && !challenge.done && !challenge.refusal) << token;
    EXPECT_EQ(acceptor.Peer().name, "master");
    wire.push_back(*challenge.reply);
    if (token != acceptorSelf.token) {
      // A side without the token gets no proof from the connector: it refuses.
      EXPECT_EQ(NetErrorOf([&] { connector.Answer(*challenge.reply); }),
                "the peer did not prove the session token (a wrong token, or not an Aura service of this session)")
          << token;
      // And a proof made with the wrong token is refused by the acceptor.
      HelloConnector liar(Hello{kProtocolVersion, Role::Master, token, "master"});
      HelloAcceptor strict(acceptorSelf, {Role::Master});
      const HelloAcceptor::Step c = strict.Next(liar.HelloMessage());
      Challenge forged = Unpack<Challenge>(*c.reply);
      forged.proof = ProveToken(token, Side::Accepting, Role::Master, Role::Slave, Unpack<Hello>(liar.HelloMessage()).nonce,
                                forged.nonce);
      const HelloAcceptor::Step last = strict.Next(liar.Answer(Pack(forged)));
      EXPECT_EQ(last.refusal.value_or("(accepted)"), "wrong session token") << token;
      continue;
    }
    wire.push_back(connector.Answer(*challenge.reply));
    const HelloAcceptor::Step welcome = acceptor.Next(wire.back());
    ASSERT_TRUE(welcome.done && welcome.reply);
    EXPECT_EQ(welcome.reply->type, MessageType::Welcome);
    EXPECT_EQ(connector.Peer().name, "slave 0");
    for (const Message& m : wire) {
      const std::string bytes(reinterpret_cast<const char*>(m.payload.data()), m.payload.size());
      EXPECT_EQ(bytes.find(token), std::string::npos) << TypeName(m.type);
    }
  }
}

TEST(MessageCodec, proofsDependOnTheTokenTheDirectionAndBothNonces) {
  const Nonce c = nonceOf(5), a = nonceOf(6);
  const Digest base = ProveToken("t", Side::Connecting, Role::Master, Role::Slave, c, a);
  EXPECT_TRUE(DigestsEqual(base, ProveToken("t", Side::Connecting, Role::Master, Role::Slave, c, a)));
  EXPECT_FALSE(DigestsEqual(base, ProveToken("u", Side::Connecting, Role::Master, Role::Slave, c, a)));
  EXPECT_FALSE(DigestsEqual(base, ProveToken("t", Side::Accepting, Role::Master, Role::Slave, c, a)));
  EXPECT_FALSE(DigestsEqual(base, ProveToken("t", Side::Connecting, Role::Display, Role::Slave, c, a)));
  EXPECT_FALSE(DigestsEqual(base, ProveToken("t", Side::Connecting, Role::Master, Role::Slave, a, c)));
  EXPECT_FALSE(DigestsEqual(NewNonce(), NewNonce()));
}

TEST(MessageCodec, typeNamesCoverKnownAndUnknownTypes) {
  EXPECT_EQ(TypeName(MessageType::SessionTable), "SessionTable");
  EXPECT_EQ(TypeName(std::uint16_t(150)), "type 150");
  EXPECT_TRUE(IsKnownType(22));
  EXPECT_TRUE(IsKnownType(100));
  EXPECT_EQ(TypeName(MessageType::Pixels), "Pixels");
  EXPECT_FALSE(IsKnownType(21));
  EXPECT_FALSE(IsKnownType(101));
  EXPECT_TRUE(IsKnownType(201));
  EXPECT_EQ(TypeName(MessageType::DisplayTilesLz4), "DisplayTilesLz4");
  EXPECT_EQ(RoleName(Role::Display), "display");
}

}  // namespace
}  // namespace aura::net
