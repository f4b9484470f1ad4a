# cluster/: a session across processes: the ARS service and client, the
# slave's ClusterSession (rank, session table, forwarding tree, compositing
# peers), the scene codec (full and delta) and the frame packets.
# may include: base scene config perf net compositing
target_sources(aura PRIVATE
  Advertise.cpp ArsService.cpp ArsClient.cpp ClusterSession.cpp SceneRecords.cpp SceneEncoder.cpp SceneReplica.cpp FramePackets.cpp)
