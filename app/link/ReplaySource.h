// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A recording in any format the decoders read (a RIMU stream: rimu simulate
// --out, a session directory's stream.rimu, the microSD log; the CSV that
// rimu decode writes; an ST DataLog file; a generic IMU CSV; a raw STIM300
// stream), detected as the CLI detects it (formats::identifyFormat), played
// back through the same pipeline as live data, paced on its own device time: bytes are read ahead only while the device time
// decoded so far is behind anchor + elapsed * speed. The source keeps its own
// small decoder for the clock, so pacing does not depend on the sink.
//
// Controls for the GUI (queued calls on the pipeline thread are fine):
// play()/pause(), setSpeed(x) from 1x to as fast as possible (x <= 0 or
// infinite), seek(t_s) to a device time (a binary search over the file by
// byte offset, each probe decoding at most 256 KiB; the bytes then continue
// from the packet boundary found - for text formats from the next line, after
// the header line again; seeked() tells the pipeline to reset its decoder,
// makeDecoder() gives the one for the file's format). A raw STIM300 stream
// has no absolute time (its counter starts anywhere): it plays, seek() is ignored. A session directory is accepted as the path. At the end of the
// file the source emits finished() but keeps the file open: seek() goes on
// from the position sought, play() starts again from the beginning.
#include <QElapsedTimer>
#include <QFile>
#include <QTimer>
#include <cmath>
#include <limits>
#include <memory>

#include "formats/FormatDetect.h"
#include "link/Source.h"

namespace rimu::link {

class ReplaySource final : public Source {
  Q_OBJECT
 public:
  explicit ReplaySource(const SourceSpec& spec, QObject* parent = nullptr);
  ~ReplaySource() override;
  void open() override;
  void close() override;
  QString describe() const override;

  bool isPaused() const { return paused_; }
  double speed() const { return speed_; }
  // Device time of the newest packet delivered; NaN before the first.
  double position_s() const { return t_s_; }
  // Device times of the first and last packet of the file (after open()).
  double start_s() const { return start_s_; }
  double end_s() const { return end_s_; }
  // The last byte was delivered (finished() was emitted); a seek() or play()
  // continues.
  bool atEnd() const { return atEnd_; }
  // The file's format (after open()) and a fresh decoder for it.
  formats::Format format() const { return format_; }
  std::unique_ptr<Decoder> makeDecoder() const;

 public slots:
  void play();
  void pause();
  void setSpeed(double x);
  void seek(double t_s);

 signals:
  void seeked(double t_s);  // bytes continue from t_s; reset the decoder

 private:
  void tick();
  void reanchor();
  double probe(qint64 offset, bool last);
  SourceSpec spec_;
  QString path_;
  QFile file_;
  QTimer timer_;
  QElapsedTimer clock_;
  void newClock();
  formats::Format format_ = formats::Format::Rimu;
  QByteArray header_;  // text formats: the header line, sent again after a seek
  bool sendHeader_ = false;
  std::unique_ptr<Decoder> clockDec_;
  double speed_ = 1;
  bool paused_ = false;
  bool atEnd_ = false;
  double anchor_s_ = std::numeric_limits<double>::quiet_NaN();
  double t_s_ = std::numeric_limits<double>::quiet_NaN();
  double start_s_ = std::numeric_limits<double>::quiet_NaN();
  double end_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace rimu::link
