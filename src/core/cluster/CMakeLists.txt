# cluster/: a session across processes: the ARS service and client, the
# slave's ClusterSession (rank, session table, forwarding tree, compositing
# peers), the scene codec (full and delta), the frame packets and ConnectAs
# (the one way a process connects and says hello).
# may include: base scene config perf net compositing
target_sources(aura PRIVATE
  Advertise.cpp ArsService.cpp ArsClient.cpp ClusterSession.cpp ConnectAs.cpp SceneRecords.cpp SceneEncoder.cpp SceneReplica.cpp FramePackets.cpp)
