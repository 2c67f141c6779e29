# SPDX-License-Identifier: GPL-3.0-or-later
# Wire formats and their decoders: the RIMU protocol (and its C99 firmware
# header rimu_protocol.h), STIM300 datagrams.
rimu_core_library(rimu_protocol
  Frames.cpp
  PacketFifo.cpp
  RimuDecoder.cpp
  Stim300.cpp
)
target_sources(rimu_protocol PRIVATE Crc32.cpp)
