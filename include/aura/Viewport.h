// A viewport: the ordered chain of processors that makes a frame.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace aura {

class Processor;
struct Frame;

class Viewport {
 public:
  Viewport(std::string type, std::vector<std::unique_ptr<Processor>> processors);
  ~Viewport();

  const std::string& Type() const { return type_; }  // default | remote | slave
  const std::vector<std::unique_ptr<Processor>>& Processors() const { return processors_; }
  void Run(Frame& frame);  // runs the processors in order, until one ends the session
  void Finish();           // after the last frame, every processor in order

 private:
  std::string type_;
  std::vector<std::unique_ptr<Processor>> processors_;
};

}  // namespace aura
