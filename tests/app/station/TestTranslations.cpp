// SPDX-License-Identifier: GPL-3.0-or-later
// The Italian translation: the .ts has no unfinished or obsolete entry, the
// compiled .qm loads for an Italian locale (and not for English), and the
// views' strings come out in Italian.
#include <QFile>
#include <QRegularExpression>
#include <QTest>
#include <QTranslator>

#include "live/LiveView.h"
#include "station/Translations.h"
#include "weights/WeightsView.h"

class TestTranslations : public QObject {
  Q_OBJECT
 private slots:
  void tsFileIsComplete() {
    QFile ts(QStringLiteral(RIMU_TS_FILE));
    QVERIFY(ts.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(ts.readAll());
    QVERIFY(text.contains("language=\"it_IT\""));
    const int messages = int(text.count("<message>"));
    QVERIFY2(messages > 150, qPrintable(QString::number(messages)));
    QCOMPARE(int(text.count("type=\"unfinished\"")), 0);
    QCOMPARE(int(text.count("type=\"vanished\"")) + int(text.count("type=\"obsolete\"")), 0);
    QVERIFY(!text.contains(QRegularExpression("<translation>\\s*</translation>")));
  }

  void italianLoadsAndTranslatesTheViews() {
    QVERIFY(!rimu::station::installTranslators(*QCoreApplication::instance(),
                                               QLocale(QLocale::English), RIMU_QM_DIR));
    QTranslator* t = rimu::station::installTranslators(*QCoreApplication::instance(),
                                                       QLocale(QLocale::Italian), RIMU_QM_DIR);
    QVERIFY(t);
    QCOMPARE(t->language(), QString("it_IT"));
    QCOMPARE(t->translate("rimu::widgets::LiveView", "Follow live"), QString("Segui dal vivo"));
    QCOMPARE(t->translate("rimu::station::MainWindow", "&Characterization"),
             QString("&Caratterizzazione"));
    rimu::widgets::LiveView live;
    QVERIFY(live.findChild<QWidget*>("follow")->property("text").toString() == "Segui dal vivo");
    rimu::widgets::WeightsView w;
    QCOMPARE(w.findChild<QWidget*>("upload")->property("text").toString(),
             QString("Carica sul dispositivo"));
    QCoreApplication::removeTranslator(t);
  }
};

QTEST_MAIN(TestTranslations)
#include "TestTranslations.moc"
