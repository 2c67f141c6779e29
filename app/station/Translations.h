// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's translations, chosen by locale: Qt's own (qtbase_*.qm from
// QLibraryInfo::TranslationsPath, for standard dialogs) and RIMU's
// (rimu_<lang>.qm, embedded under :/i18n by qt_add_lrelease). English needs
// none. The translators are children of `app`.
#include <QLocale>
#include <QString>

class QCoreApplication;
class QTranslator;

namespace rimu::station {

// Returns RIMU's translator when one was found for `locale` in `dir`, else nullptr.
QTranslator* installTranslators(QCoreApplication& app, const QLocale& locale,
                                const QString& dir = QStringLiteral(":/i18n"));

}  // namespace rimu::station
