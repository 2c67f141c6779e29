// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/Translations.h"

#include <QCoreApplication>
#include <QLibraryInfo>
#include <QTranslator>

namespace rimu::station {

QTranslator* installTranslators(QCoreApplication& app, const QLocale& locale, const QString& dir) {
  auto* qt = new QTranslator(&app);
  if (qt->load(locale, QStringLiteral("qtbase"), QStringLiteral("_"),
               QLibraryInfo::path(QLibraryInfo::TranslationsPath)))
    QCoreApplication::installTranslator(qt);
  else
    delete qt;
  auto* rimu = new QTranslator(&app);
  if (rimu->load(locale, QStringLiteral("rimu"), QStringLiteral("_"), dir)) {
    QCoreApplication::installTranslator(rimu);
    return rimu;
  }
  delete rimu;
  return nullptr;
}

}  // namespace rimu::station
