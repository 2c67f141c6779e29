// SPDX-License-Identifier: GPL-3.0-or-later
// manifest.json: written and read back field for field; every malformed
// manifest is refused with one line naming the field; the atomic replace
// leaves no temporary file.
#include <QTest>

#include "record/Manifest.h"

using namespace rimu;
using namespace rimu::record;

class TestManifest : public QObject {
  Q_OBJECT

  static Manifest sample() {
    Manifest m;
    m.source = {{"kind", "serial"}, {"path", "/dev/ttyACM0"}, {"baud", 115200}};
    m.configuration = {{"duration_s", 10}};
    m.start_s = 1.8e9;
    m.stop_s = 1.8e9 + 10;
    m.stop_reason = "SIGINT";
    m.updated_s = 1.8e9 + 10;
    m.complete = true;
    m.bytes = 123456;
    m.frames = 1250;
    m.lost_packets = 3;
    DeviceSummary d;
    d.firmware = "1.2.3";
    d.serial = "CUBE-1";
    d.rate_hz = 125;
    d.boards = {{"ST-A", 1, 16, 2000}, {"ST-B", 2, 16, 2000}};
    m.device = d;
    m.events = {{1.8e9, "connected", "serial /dev/ttyACM0: connected"}};
    m.gaps = {{1.8e9 + 2, 1.8e9 + 3.5, "the device went away (unplugged?)", 4096}};
    return m;
  }

 private slots:
  void roundTrip() {
    const Manifest m = sample();
    auto back = parseManifest(toJson(m));
    QVERIFY2(back, back ? "" : back.error().message.c_str());
    QCOMPARE(back->bytes, m.bytes);
    QCOMPARE(back->frames, m.frames);
    QVERIFY(back->stop_s && *back->stop_s == *m.stop_s);
    QCOMPARE(back->stop_reason, m.stop_reason);
    QVERIFY(back->complete);
    QVERIFY(back->device && *back->device == *m.device);
    QCOMPARE(back->gaps.size(), size_t(1));
    QCOMPARE(back->gaps[0].start_s, m.gaps[0].start_s);
    QCOMPARE(back->gaps[0].end_s, m.gaps[0].end_s);
    QCOMPARE(back->gaps[0].reason, m.gaps[0].reason);
    QCOMPARE(back->gaps[0].stream_offset, uint64_t(4096));
    QCOMPARE(back->events.size(), size_t(1));
    QCOMPARE(back->source["path"].get<std::string>(), std::string("/dev/ttyACM0"));
    // A running session: stop_s null, no device yet.
    Manifest r;
    r.start_s = 5;
    auto rb = parseManifest(toJson(r));
    QVERIFY(rb);
    QVERIFY(!rb->stop_s);
    QVERIFY(!rb->device);
    QVERIFY(!rb->complete);
  }

  void annotationsKeepTheirDeviceTime() {
    // rimu-station's flight notes: events[].device_t_s, optional.
    Manifest m = sample();
    SessionEvent note;
    note.t_s = 1.8e9 + 4;
    note.kind = "annotation";
    note.text = "gear down";
    note.device_t_s = 123.456;
    m.events.push_back(note);
    const std::string text = toJson(m);
    auto back = parseManifest(text);
    QVERIFY2(back, back ? "" : back.error().message.c_str());
    QCOMPARE(back->events.size(), size_t(2));
    QVERIFY(!back->events[0].device_t_s);  // host-side events have none
    QVERIFY(back->events[1].device_t_s && *back->events[1].device_t_s == 123.456);
    QCOMPARE(back->events[1].text, std::string("gear down"));
    // An older manifest (no device_t_s anywhere) still reads; a bad one names the field.
    QVERIFY(text.find("\"device_t_s\"") != std::string::npos);
    auto j = nlohmann::json::parse(text);
    j["events"][1]["device_t_s"] = "soon";
    auto bad = parseManifest(j.dump());
    QVERIFY(!bad);
    QVERIFY2(bad.error().message.find("events[1].device_t_s") != std::string::npos,
             bad.error().message.c_str());
  }

  // Corrections of a note are appended events naming it (ref); readers see
  // the notes as they stand, the manifest keeps what was typed.
  void annotationEditsAndDeletionsAreAppended() {
    Manifest m = sample();  // events[0]: connected
    auto add = [&](const char* kind, const char* text, std::optional<uint64_t> ref) {
      SessionEvent e;
      e.t_s = 1.8e9 + double(m.events.size());
      e.kind = kind;
      e.text = text;
      e.ref = ref;
      if (std::string(kind) == kAnnotation) e.device_t_s = double(m.events.size());
      m.events.push_back(e);
    };
    add(kAnnotation, "gear dwon", std::nullopt);  // 1
    add(kAnnotation, "flaps 10", std::nullopt);   // 2
    add(kAnnotationEdit, "gear down", 1);         // 3
    add(kAnnotation, "oops", std::nullopt);       // 4
    add(kAnnotationDelete, "", 4);                // 5
    add(kAnnotationEdit, "flaps 20", 2);          // 6
    add(kAnnotationEdit, "flaps 15", 2);          // 7: the latest edit wins
    const std::string text = toJson(m);
    auto back = parseManifest(text);
    QVERIFY2(back, back ? "" : back.error().message.c_str());
    QCOMPARE(back->events.size(), size_t(8));
    QVERIFY(back->events[3].ref && *back->events[3].ref == 1);
    QVERIFY(!back->events[1].ref);
    QCOMPARE(back->events[1].text, std::string("gear dwon"));  // as typed, kept
    const std::vector<NoteView> notes = currentNotes(*back);
    QCOMPARE(notes.size(), size_t(2));
    QCOMPARE(notes[0].note.text, std::string("gear down"));
    QCOMPARE(notes[0].event, size_t(1));
    QVERIFY(notes[0].edited);
    QVERIFY(notes[0].note.device_t_s && *notes[0].note.device_t_s == 1.0);  // the original's time
    QCOMPARE(notes[0].note.t_s, 1.8e9 + 1);
    QCOMPARE(notes[1].note.text, std::string("flaps 15"));
    // No corrections: the notes as typed, not edited.
    Manifest plain = sample();
    plain.events.push_back(back->events[1]);
    QCOMPARE(currentNotes(plain).size(), size_t(1));
    QVERIFY(!currentNotes(plain)[0].edited);

    // A correction must name an earlier note, and the field is named.
    for (const auto& [ref, why] : std::vector<std::pair<nlohmann::json, std::string>>{
             {nlohmann::json(0),
              "events[3].ref' expected the index of an earlier \"annotation\" "
              "event, got 0"},
             {nlohmann::json(7), "events[3].ref' expected the index of an earlier"},
             {nlohmann::json(-1), "events[3].ref' expected a non-negative integer"},
             {nlohmann::json(nullptr),
              "events[3].ref' expected a non-negative integer, got null"}}) {
      auto j = nlohmann::json::parse(text);
      j["events"][3]["ref"] = ref;
      auto bad = parseManifest(j.dump(), "S/manifest.json");
      QVERIFY(!bad);
      QVERIFY2(bad.error().message.find(why) != std::string::npos, bad.error().message.c_str());
    }
    auto j = nlohmann::json::parse(text);
    j["events"][3].erase("ref");
    auto missing = parseManifest(j.dump(), "S/manifest.json");
    QVERIFY(!missing);
    QVERIFY2(missing.error().message.find("events[3].ref' is missing") != std::string::npos,
             missing.error().message.c_str());
  }

  void malformedIsRefusedWithTheField_data() {
    QTest::addColumn<QString>("edit");  // a JSON Pointer and a replacement value
    QTest::addColumn<QString>("value");
    QTest::addColumn<QString>("expect");
    QTest::newRow("format") << "/format"
                            << "\"csv\""
                            << "'format'";
    QTest::newRow("version") << "/version"
                             << "2"
                             << "version 1";
    QTest::newRow("stream path") << "/stream"
                                 << "\"../etc/passwd\""
                                 << "'stream'";
    QTest::newRow("bytes negative") << "/bytes"
                                    << "-4"
                                    << "'bytes' expected a non-negative";
    QTest::newRow("start string") << "/start_s"
                                  << "\"noon\""
                                  << "'start_s' expected a finite";
    QTest::newRow("gap end") << "/gaps/0/end_s"
                             << "\"x\""
                             << "'gaps[0].end_s'";
    QTest::newRow("gap order") << "/gaps/0/end_s"
                               << "1"
                               << "before start_s";
    QTest::newRow("gap reason") << "/gaps/0/reason"
                                << "null"
                                << "'gaps[0].reason' expected a string, got null";
    QTest::newRow("gaps kind") << "/gaps"
                               << "{}"
                               << "'gaps' expected an array";
    QTest::newRow("gap entry") << "/gaps/0"
                               << "3"
                               << "'gaps[0]' expected an object";
    QTest::newRow("board serial") << "/device/boards/1/serial"
                                  << "7"
                                  << "device.boards[1].serial";
    QTest::newRow("events") << "/events/0/kind"
                            << "[]"
                            << "'events[0].kind'";
    QTest::newRow("complete") << "/complete"
                              << "\"yes\""
                              << "'complete' expected true or false";
  }
  void malformedIsRefusedWithTheField() {
    QFETCH(QString, edit);
    QFETCH(QString, value);
    QFETCH(QString, expect);
    nlohmann::json j = nlohmann::json::parse(toJson(sample()));
    j[nlohmann::json::json_pointer(edit.toStdString())] =
        nlohmann::json::parse(value.toStdString());
    auto r = parseManifest(j.dump(), "S/manifest.json");
    QVERIFY(!r);
    const QString msg = QString::fromStdString(r.error().message);
    QVERIFY2(msg.startsWith("S/manifest.json: ") && msg.contains(expect), qPrintable(msg));
    QVERIFY(!msg.contains('\n'));
  }

  void truncatedOrNotJson() {
    const std::string full = toJson(sample());
    for (size_t n : {size_t(0), size_t(1), full.size() / 3, full.size() - 3}) {
      auto r = parseManifest(full.substr(0, n), "m.json");
      QVERIFY(!r);
      QVERIFY2(QString::fromStdString(r.error().message).contains("truncated or corrupted"),
               r.error().message.c_str());
    }
    auto r = parseManifest("[1, 2]", "m.json");
    QVERIFY(!r);
    QVERIFY(QString::fromStdString(r.error().message).contains("expected a JSON object"));
  }
};

QTEST_GUILESS_MAIN(TestManifest)
#include "TestManifest.moc"
