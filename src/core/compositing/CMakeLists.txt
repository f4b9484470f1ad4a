# compositing/: combining the ranks' images: the over kernels, regions and
# tiles, the sparse codecs, the Communicator between ranks and one file per
# strategy behind the strategy table (docs/compositing/). MpiCommunicator
# only with AURA_WITH_MPI.
# may include: base config perf net gl
target_sources(aura PRIVATE
  OverKernels.cpp AlphaConversion.cpp Region.cpp Tile.cpp Compositor.cpp CpuCompositor.cpp GlCompositor.cpp
  Sparse.cpp SparseRect.cpp SparseRle.cpp
  Communicator.cpp Mailbox.cpp InProcessGroup.cpp TcpCommunicator.cpp
  CompositingStrategy.cpp StrategyTable.cpp PixelExchange.cpp LinkModel.cpp SwapPlan.cpp
  NormalStrategy.cpp BinarySwapStrategy.cpp DirectSendStrategy.cpp PipelineStrategy.cpp
  StencilStrategy.cpp)
if(AURA_WITH_MPI)
  target_sources(aura PRIVATE MpiCommunicator.cpp)
endif()
