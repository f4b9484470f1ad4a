#include "core/compositing/InProcessGroup.h"

#include <utility>

#include "aura/Error.h"
#include "core/compositing/Mailbox.h"

namespace aura {

struct InProcessGroup::Shared {
  std::vector<std::unique_ptr<Mailbox>> boxes;
  std::optional<double> linkRate;
};

namespace {

using Ms = std::chrono::milliseconds;

class InProcessCommunicator final : public Communicator {
 public:
  InProcessCommunicator(int rank, int size, Ms timeout, InProcessGroup::Shared& shared)
      : Communicator(rank, size, timeout), boxes_(shared.boxes), rate_(shared.linkRate) {}

 private:
  void doSend(int rank, std::uint32_t tag, std::vector<std::byte> bytes) override {
    boxes_[rank]->Put(Rank(), tag, Frame(), std::move(bytes));
  }
  bool doReceive(int rank, std::uint32_t tag, Ms timeout, std::vector<std::byte>& out) override {
    return boxes_[Rank()]->Take(rank, tag, Frame(), timeout, out, Who());
  }
  void doSetFrame(std::uint64_t frame) override { boxes_[Rank()]->Purge(frame); }
  std::optional<double> doLinkRate(int) const override { return rate_; }

  std::vector<std::unique_ptr<Mailbox>>& boxes_;
  const std::optional<double>& rate_;
};

}  // namespace

InProcessGroup::InProcessGroup(int size, std::chrono::milliseconds timeout) : shared_(std::make_shared<Shared>()) {
  AURA_ASSERT(size >= 1, "aura::InProcessGroup: a world of " + std::to_string(size) + " ranks");
  for (int r = 0; r < size; ++r) shared_->boxes.push_back(std::make_unique<Mailbox>());
  for (int r = 0; r < size; ++r)
    ranks_.push_back(std::make_unique<InProcessCommunicator>(r, size, timeout, *shared_));
}

InProcessGroup::~InProcessGroup() = default;

void InProcessGroup::SetLinkRate(std::optional<double> bytesPerSecond) { shared_->linkRate = bytesPerSecond; }

Communicator& InProcessGroup::At(int rank) {
  AURA_ASSERT(rank >= 0 && rank < Size(), "aura::InProcessGroup::At(): rank " + std::to_string(rank) +
                                              " in a world of " + std::to_string(Size()));
  return *ranks_[std::size_t(rank)];
}

}  // namespace aura
