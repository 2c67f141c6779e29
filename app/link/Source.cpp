// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/Source.h"

#include "link/DemoSource.h"
#include "link/NetworkSource.h"
#include "link/ReplaySource.h"
#include "link/SerialSource.h"

namespace rimu::link {

std::unique_ptr<Source> makeSource(const SourceSpec& spec) {
  switch (spec.kind) {
    case SourceSpec::Demo:
      return std::make_unique<DemoSource>(spec);
    case SourceSpec::Serial:
      return std::make_unique<SerialSource>(spec);
    case SourceSpec::Replay:
      return std::make_unique<ReplaySource>(spec);
    case SourceSpec::Network:
      return std::make_unique<NetworkSource>(spec);
  }
  return nullptr;
}

Result<SourceSpec> portSpec(const QString& text, qint32 baud) {
  SourceSpec s;
  s.path = text;
  s.baud = baud;
  if (isNetworkUrl(text)) {
    if (auto a = parseNetworkAddress(text); !a) return a.error();
    s.kind = SourceSpec::Network;
  } else {
    s.kind = SourceSpec::Serial;
  }
  return s;
}

}  // namespace rimu::link
