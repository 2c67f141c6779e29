<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="it_IT">
<context>
    <name>QObject</name>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>%1 min</source>
        <translation>%1 min</translation>
    </message>
    <message>
        <source>%1 h</source>
        <translation>%1 h</translation>
    </message>
    <message>
        <source>Paper (1 / (B·N))</source>
        <translation>Articolo (1 / (B·N))</translation>
    </message>
    <message>
        <source>Inverse variance (1 / N²)</source>
        <translation>Varianza inversa (1 / N²)</translation>
    </message>
    <message>
        <source>Equal</source>
        <translation>Uguali</translation>
    </message>
    <message>
        <source>RIMU cube (ST VCP 0483:5740)</source>
        <translation>cubo RIMU (ST VCP 0483:5740)</translation>
    </message>
</context>
<context>
    <name>QWidget</name>
    <message>
        <source>Cannot export the plot to %1: %2</source>
        <translation>Impossibile esportare il grafico in %1: %2</translation>
    </message>
    <message>
        <source>the file cannot be written</source>
        <translation>il file non può essere scritto</translation>
    </message>
    <message>
        <source>unknown file type &quot;%1&quot; (expected .png or .svg)</source>
        <translation>tipo di file sconosciuto &quot;%1&quot; (atteso .png o .svg)</translation>
    </message>
</context>
<context>
    <name>rimu::link::DemoSource</name>
    <message>
        <source>demo device (%1 profile, x%2)</source>
        <translation>dispositivo demo (profilo %1, x%2)</translation>
    </message>
    <message>
        <source>demo device: simulator configuration: %1</source>
        <translation>dispositivo demo: configurazione del simulatore: %1</translation>
    </message>
    <message>
        <source>demo device: %1</source>
        <translation>dispositivo demo: %1</translation>
    </message>
    <message>
        <source>demo device: end of its %1 s run</source>
        <translation>dispositivo demo: fine della sua corsa di %1 s</translation>
    </message>
</context>
<context>
    <name>rimu::link::NetworkSource</name>
    <message>
        <source>udp %1:%2</source>
        <translation>udp %1:%2</translation>
    </message>
    <message>
        <source>tcp %1:%2</source>
        <translation>tcp %1:%2</translation>
    </message>
    <message>
        <source>%1: udp needs a numeric local address to bind (0.0.0.0 for every interface), not &apos;%2&apos;</source>
        <translation>%1: udp richiede un indirizzo locale numerico a cui legarsi (0.0.0.0 per ogni interfaccia), non &apos;%2&apos;</translation>
    </message>
    <message>
        <source>%1: cannot bind: %2</source>
        <translation>%1: impossibile legarsi alla porta: %2</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>%1: %2; reconnecting</source>
        <translation>%1: %2; riconnessione in corso</translation>
    </message>
</context>
<context>
    <name>rimu::link::ReplaySource</name>
    <message>
        <source>replay %1 (%2)</source>
        <translation>riproduzione %1 (%2)</translation>
    </message>
    <message>
        <source>replay %1: cannot open: %2</source>
        <translation>riproduzione %1: impossibile aprire: %2</translation>
    </message>
    <message>
        <source>replay %1: end of file</source>
        <translation>riproduzione %1: fine del file</translation>
    </message>
    <message>
        <source>replay %1: %2</source>
        <translation>riproduzione %1: %2</translation>
    </message>
</context>
<context>
    <name>rimu::link::SerialSource</name>
    <message>
        <source>serial %1: connected again</source>
        <translation>seriale %1: di nuovo connessa</translation>
    </message>
    <message>
        <source>no data for %1 s</source>
        <translation>nessun dato da %1 s</translation>
    </message>
    <message>
        <source>serial %1</source>
        <translation>seriale %1</translation>
    </message>
    <message>
        <source>serial %1: cannot open: %2</source>
        <translation>seriale %1: impossibile aprire: %2</translation>
    </message>
    <message>
        <source>serial %1: connected</source>
        <translation>seriale %1: connessa</translation>
    </message>
    <message>
        <source>the device went away (unplugged?)</source>
        <translation>il dispositivo è sparito (scollegato?)</translation>
    </message>
    <message>
        <source>serial %1: %2; reconnecting every %3 s</source>
        <translation>seriale %1: %2; nuovo tentativo ogni %3 s</translation>
    </message>
    <message>
        <source>serial %1: %2</source>
        <translation>seriale %1: %2</translation>
    </message>
</context>
<context>
    <name>rimu::session::Pipeline</name>
    <message>
        <source>station closed</source>
        <translation>stazione chiusa</translation>
    </message>
    <message>
        <source>connected to %1</source>
        <translation>connesso a %1</translation>
    </message>
    <message>
        <source>the source failed: %1</source>
        <translation>la sorgente non funziona: %1</translation>
    </message>
    <message>
        <source>connecting to %1</source>
        <translation>connessione a %1</translation>
    </message>
    <message>
        <source>disconnected</source>
        <translation>disconnesso</translation>
    </message>
    <message>
        <source>disconnected from %1</source>
        <translation>disconnesso da %1</translation>
    </message>
    <message>
        <source>the weight table does not fit this device (%1); equal weights</source>
        <translation>la tabella dei pesi non è adatta a questo dispositivo (%1); pesi uguali</translation>
    </message>
    <message>
        <source>already recording to %1</source>
        <translation>registrazione già in corso in %1</translation>
    </message>
    <message>
        <source>Cannot record: %1</source>
        <translation>Impossibile registrare: %1</translation>
    </message>
    <message>
        <source>Recording to %1</source>
        <translation>Registrazione in %1</translation>
    </message>
    <message>
        <source>stopped by the user</source>
        <translation>fermata dall&apos;utente</translation>
    </message>
    <message>
        <source>Recording finished: %1 (%2)</source>
        <translation>Registrazione terminata: %1 (%2)</translation>
    </message>
    <message>
        <source>Recording stopped: %1</source>
        <translation>Registrazione fermata: %1</translation>
    </message>
    <message>
        <source>replaying %1 from %2 s</source>
        <translation>riproduzione di %1 da %2 s</translation>
    </message>
</context>
<context>
    <name>rimu::station::CatalogView</name>
    <message>
        <source>No catalog open.</source>
        <translation>Nessun catalogo aperto.</translation>
    </message>
    <message>
        <source>&amp;Open catalog…</source>
        <translation>&amp;Apri catalogo…</translation>
    </message>
    <message>
        <source>Open or create an SQLite catalog file (kept in the preferences)</source>
        <translation>Apri o crea un file di catalogo SQLite (memorizzato nelle preferenze)</translation>
    </message>
    <message>
        <source>&amp;Reload</source>
        <translation>&amp;Ricarica</translation>
    </message>
    <message>
        <source>Read the catalog again (e.g. after a `rimu catalog import`)</source>
        <translation>Rileggi il catalogo (ad es. dopo un `rimu catalog import`)</translation>
    </message>
    <message>
        <source>Import current &amp;characterization…</source>
        <translation>Importa la &amp;caratterizzazione corrente…</translation>
    </message>
    <message>
        <source>Import the noise parameters and Allan curves of this station&apos;s characterization session</source>
        <translation>Importa i parametri di rumore e le curve di Allan della sessione di caratterizzazione di questa stazione</translation>
    </message>
    <message>
        <source>Import &amp;Allan JSON…</source>
        <translation>Importa JSON di &amp;Allan…</translation>
    </message>
    <message>
        <source>Import an Allan JSON (rimu allan --json) or a session directory</source>
        <translation>Importa un JSON di Allan (rimu allan --json) o una cartella di sessione</translation>
    </message>
    <message>
        <source>&amp;Generate report…</source>
        <translation>&amp;Genera rapporto…</translation>
    </message>
    <message>
        <source>PDF report of the selected batch (each board&apos;s newest session)</source>
        <translation>Rapporto PDF del lotto selezionato (la sessione più recente di ogni scheda)</translation>
    </message>
    <message>
        <source>Batch</source>
        <translation>Lotto</translation>
    </message>
    <message>
        <source>Boards</source>
        <translation>Schede</translation>
    </message>
    <message>
        <source>Sessions</source>
        <translation>Sessioni</translation>
    </message>
    <message>
        <source>Weight tables</source>
        <translation>Tabelle dei pesi</translation>
    </message>
    <message>
        <source>Created (UTC)</source>
        <translation>Creato (UTC)</translation>
    </message>
    <message>
        <source> σ</source>
        <translation> σ</translation>
    </message>
    <message>
        <source>A value further than k robust sigmas (1.4826·MAD) from the batch median is an outlier</source>
        <translation>Un valore distante più di k sigma robuste (1,4826·MAD) dalla mediana del lotto è anomalo</translation>
    </message>
    <message>
        <source>Choose a batch.</source>
        <translation>Scegli un lotto.</translation>
    </message>
    <message>
        <source>Outliers beyond</source>
        <translation>Anomali oltre</translation>
    </message>
    <message>
        <source>Each board&apos;s newest session; select a board for its history.</source>
        <translation>La sessione più recente di ogni scheda; seleziona una scheda per la sua storia.</translation>
    </message>
    <message>
        <source>&amp;Boards</source>
        <translation>&amp;Schede</translation>
    </message>
    <message>
        <source>Select a board in the Boards page.</source>
        <translation>Seleziona una scheda nella pagina Schede.</translation>
    </message>
    <message>
        <source>The term plotted over the board&apos;s sessions</source>
        <translation>Il termine tracciato sulle sessioni della scheda</translation>
    </message>
    <message>
        <source>no board selected</source>
        <translation>nessuna scheda selezionata</translation>
    </message>
    <message>
        <source>Term</source>
        <translation>Termine</translation>
    </message>
    <message>
        <source>&amp;History</source>
        <translation>S&amp;toria</translation>
    </message>
    <message>
        <source>Batch A</source>
        <translation>Lotto A</translation>
    </message>
    <message>
        <source>Batch B</source>
        <translation>Lotto B</translation>
    </message>
    <message>
        <source>Per sensor and term, axes and boards pooled; DIFFERS when the medians are more than two combined standard errors apart (a screening test).</source>
        <translation>Per sensore e termine, assi e schede raggruppati; DIVERSO quando le mediane distano più di due errori standard combinati (un test di screening).</translation>
    </message>
    <message>
        <source>Co&amp;mpare</source>
        <translation>Co&amp;nfronta</translation>
    </message>
    <message>
        <source>Id</source>
        <translation>Id</translation>
    </message>
    <message>
        <source>Cube</source>
        <translation>Cubo</translation>
    </message>
    <message>
        <source>Version</source>
        <translation>Versione</translation>
    </message>
    <message>
        <source>Calibrated (UTC)</source>
        <translation>Calibrato (UTC)</translation>
    </message>
    <message>
        <source>Session</source>
        <translation>Sessione</translation>
    </message>
    <message>
        <source>Reference</source>
        <translation>Riferimento</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>Origine</translation>
    </message>
    <message>
        <source>File</source>
        <translation>File</translation>
    </message>
    <message>
        <source>&amp;Export calibration…</source>
        <translation>&amp;Esporta calibrazione…</translation>
    </message>
    <message>
        <source>Write the selected calibration&apos;s file, byte for byte as imported</source>
        <translation>Scrivi il file della calibrazione selezionata, byte per byte come importato</translation>
    </message>
    <message>
        <source>Calibration files (rimu catalog import-calibration), versioned per cube.</source>
        <translation>File di calibrazione (rimu catalog import-calibration), con versioni per cubo.</translation>
    </message>
    <message>
        <source>Ca&amp;librations</source>
        <translation>Ca&amp;librazioni</translation>
    </message>
    <message>
        <source>Opening %1 …</source>
        <translation>Apertura di %1 …</translation>
    </message>
    <message>
        <source>Catalog: %1 (schema version %2)</source>
        <translation>Catalogo: %1 (versione dello schema %2)</translation>
    </message>
    <message>
        <source>Catalog %1 opened.</source>
        <translation>Catalogo %1 aperto.</translation>
    </message>
    <message>
        <source>Open or create a catalog</source>
        <translation>Apri o crea un catalogo</translation>
    </message>
    <message>
        <source>SQLite catalogs (*.sqlite *.db);;All files (*)</source>
        <translation>Cataloghi SQLite (*.sqlite *.db);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>Serial</source>
        <translation>Numero di serie</translation>
    </message>
    <message>
        <source>Face</source>
        <translation>Faccia</translation>
    </message>
    <message>
        <source>median %1, robust sigma %2 %3 (n = %4)</source>
        <translation>mediana %1, sigma robusta %2 %3 (n = %4)</translation>
    </message>
    <message>
        <source>z = %1 robust sigmas from the batch median</source>
        <translation>z = %1 sigma robuste dalla mediana del lotto</translation>
    </message>
    <message>
        <source>OUTLIER: z = %1 (beyond %2 robust sigmas)</source>
        <translation>ANOMALO: z = %1 (oltre %2 sigma robuste)</translation>
    </message>
    <message>
        <source>%1 — boards: %2, sessions: %3, weight tables: %4; outliers: %5</source>
        <translation>%1 — schede: %2, sessioni: %3, tabelle dei pesi: %4; anomali: %5</translation>
    </message>
    <message>
        <source>Board %1 — batch %2, face %3, sessions: %4</source>
        <translation>Scheda %1 — lotto %2, faccia %3, sessioni: %4</translation>
    </message>
    <message>
        <source>Kind</source>
        <translation>Tipo</translation>
    </message>
    <message>
        <source>Start (UTC)</source>
        <translation>Inizio (UTC)</translation>
    </message>
    <message>
        <source>Slot</source>
        <translation>Posizione</translation>
    </message>
    <message>
        <source>Temperature</source>
        <translation>Temperatura</translation>
    </message>
    <message>
        <source>no determined term in this board&apos;s sessions</source>
        <translation>nessun termine determinato nelle sessioni di questa scheda</translation>
    </message>
    <message>
        <source>%1 %2 %3 over sessions</source>
        <translation>%1 %2 %3 nelle sessioni</translation>
    </message>
    <message>
        <source>session</source>
        <translation>sessione</translation>
    </message>
    <message>
        <source>Sensor</source>
        <translation>Sensore</translation>
    </message>
    <message>
        <source>Unit</source>
        <translation>Unità</translation>
    </message>
    <message>
        <source>n A</source>
        <translation>n A</translation>
    </message>
    <message>
        <source>Median A</source>
        <translation>Mediana A</translation>
    </message>
    <message>
        <source>Sigma A</source>
        <translation>σ robusta A</translation>
    </message>
    <message>
        <source>n B</source>
        <translation>n B</translation>
    </message>
    <message>
        <source>Median B</source>
        <translation>Mediana B</translation>
    </message>
    <message>
        <source>Sigma B</source>
        <translation>σ robusta B</translation>
    </message>
    <message>
        <source>B/A</source>
        <translation>B/A</translation>
    </message>
    <message>
        <source>Verdict</source>
        <translation>Esito</translation>
    </message>
    <message>
        <source>only one batch</source>
        <translation>un solo lotto</translation>
    </message>
    <message>
        <source>DIFFERS</source>
        <translation>DIVERSO</translation>
    </message>
    <message>
        <source>same</source>
        <translation>uguale</translation>
    </message>
    <message>
        <source>Import an Allan JSON</source>
        <translation>Importa un JSON di Allan</translation>
    </message>
    <message>
        <source>Allan JSON (*.json);;All files (*)</source>
        <translation>JSON di Allan (*.json);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>No catalog is open.</source>
        <translation>Nessun catalogo è aperto.</translation>
    </message>
    <message>
        <source>This station has no characterization session.</source>
        <translation>Questa stazione non ha una sessione di caratterizzazione.</translation>
    </message>
    <message>
        <source>Computing the noise parameters of the characterization…</source>
        <translation>Calcolo dei parametri di rumore della caratterizzazione…</translation>
    </message>
    <message>
        <source>%1: no board gyroscope or accelerometer channels (b&lt;N&gt;.gyr.*, b&lt;N&gt;.acc.*)</source>
        <translation>%1: nessun canale di giroscopio o accelerometro delle schede (b&lt;N&gt;.gyr.*, b&lt;N&gt;.acc.*)</translation>
    </message>
    <message>
        <source>Import into the catalog</source>
        <translation>Importa nel catalogo</translation>
    </message>
    <message>
        <source>e.g. B2025-03</source>
        <translation>ad es. B2025-03</translation>
    </message>
    <message>
        <source>Face (+X … −Z)</source>
        <translation>Faccia (+X … −Z)</translation>
    </message>
    <message>
        <source>An empty serial becomes BATCH-bN. A board already in another batch is refused; nothing is imported then.</source>
        <translation>Un numero di serie vuoto diventa LOTTO-bN. Una scheda già in un altro lotto viene rifiutata; in tal caso non si importa nulla.</translation>
    </message>
    <message>
        <source>&amp;Import</source>
        <translation>&amp;Importa</translation>
    </message>
    <message>
        <source>&amp;Batch</source>
        <translation>&amp;Lotto</translation>
    </message>
    <message>
        <source>Session &amp;kind</source>
        <translation>&amp;Tipo di sessione</translation>
    </message>
    <message>
        <source>%1 — boards: %2</source>
        <translation>%1 — schede: %2</translation>
    </message>
    <message>
        <source>%1: face &apos;%2&apos;: expected one of +X -X +Y -Y +Z -Z</source>
        <translation>%1: faccia &apos;%2&apos;: atteso uno tra +X -X +Y -Y +Z -Z</translation>
    </message>
    <message>
        <source>Catalog: %1 into batch %2.</source>
        <translation>Catalogo: %1 nel lotto %2.</translation>
    </message>
    <message>
        <source>Report of batch %1</source>
        <translation>Rapporto del lotto %1</translation>
    </message>
    <message>
        <source>PDF (*.pdf)</source>
        <translation>PDF (*.pdf)</translation>
    </message>
    <message>
        <source>Choose a batch for the report.</source>
        <translation>Scegli un lotto per il rapporto.</translation>
    </message>
    <message>
        <source>Writing the report of batch %1…</source>
        <translation>Scrittura del rapporto del lotto %1…</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Annulla</translation>
    </message>
    <message>
        <source>Report written: %1 (%2 pages).</source>
        <translation>Rapporto scritto: %1 (%2 pagine).</translation>
    </message>
    <message>
        <source>Report cancelled.</source>
        <translation>Rapporto annullato.</translation>
    </message>
    <message>
        <source>Select a calibration to export.</source>
        <translation>Seleziona una calibrazione da esportare.</translation>
    </message>
    <message>
        <source>Export calibration</source>
        <translation>Esporta calibrazione</translation>
    </message>
    <message>
        <source>Calibration (*.json)</source>
        <translation>Calibrazione (*.json)</translation>
    </message>
    <message>
        <source>Calibration %1 written to %2 (%3 bytes).</source>
        <translation>Calibrazione %1 scritta in %2 (%3 byte).</translation>
    </message>
    <message>
        <source>&amp;Import calibration…</source>
        <translation>&amp;Importa calibrazione…</translation>
    </message>
    <message>
        <source>Store a calibration file of rimu calibrate as the next version of a cube</source>
        <translation>Salva un file di calibrazione di rimu calibrate come versione successiva di un cubo</translation>
    </message>
    <message>
        <source>Import calibration</source>
        <translation>Importa calibrazione</translation>
    </message>
    <message>
        <source>Calibration (*.json);;All files (*)</source>
        <translation>Calibrazione (*.json);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>Cube the calibration belongs to (a new id starts at version 1):</source>
        <translation>Cubo a cui appartiene la calibrazione (un nuovo id parte dalla versione 1):</translation>
    </message>
    <message>
        <source>Import calibration: no cube id given; nothing imported.</source>
        <translation>Importa calibrazione: nessun id del cubo indicato; nulla è stato importato.</translation>
    </message>
    <message>
        <source>Calibration imported: cube %1, version %2, %3 boards.</source>
        <translation>Calibrazione importata: cubo %1, versione %2, %3 schede.</translation>
    </message>
    <message>
        <source>Calibration not imported: %1</source>
        <translation>Calibrazione non importata: %1</translation>
    </message>
    <message>
        <source>E&amp;xclude from the fusion</source>
        <translation>E&amp;scludi dalla fusione</translation>
    </message>
    <message>
        <source>The batch&apos;s newest weight table without the selected outlier board (weight 0, the others renormalised), opened in the Weights view</source>
        <translation>La tabella dei pesi più recente del lotto senza la scheda anomala selezionata (peso 0, le altre rinormalizzate), aperta nella vista Pesi</translation>
    </message>
    <message>
        <source>Exclude: select a board first.</source>
        <translation>Escludi: seleziona prima una scheda.</translation>
    </message>
    <message>
        <source>%1 (%2) excluded from batch %3&apos;s weight table version %4</source>
        <translation>%1 (%2) esclusa dalla tabella dei pesi del lotto %3, versione %4</translation>
    </message>
    <message>
        <source>Exclude: %1</source>
        <translation>Escludi: %1</translation>
    </message>
    <message>
        <source>Lab &amp;server…</source>
        <translation>&amp;Server del laboratorio…</translation>
    </message>
    <message>
        <source>Open a lab&apos;s shared PostgreSQL catalog, postgresql://USER@HOST/DB (kept in the preferences)</source>
        <translation>Apre il catalogo PostgreSQL condiviso del laboratorio, postgresql://UTENTE@HOST/DB (conservato nelle preferenze)</translation>
    </message>
    <message>
        <source>Lab server</source>
        <translation>Server del laboratorio</translation>
    </message>
    <message>
        <source>PostgreSQL catalog (the password comes from ~/.pgpass or a service file, never from here):</source>
        <translation>Catalogo PostgreSQL (la password viene da ~/.pgpass o da un file di servizio, mai da qui):</translation>
    </message>
    <message>
        <source>expected postgresql://USER@HOST[:PORT]/DB</source>
        <translation>atteso postgresql://UTENTE@HOST[:PORTA]/DB</translation>
    </message>
</context>
<context>
    <name>rimu::station::DevicePanel</name>
    <message>
        <source>Demo device</source>
        <translation>Dispositivo demo</translation>
    </message>
    <message>
        <source>Serial port</source>
        <translation>Porta seriale</translation>
    </message>
    <message>
        <source>Replay file</source>
        <translation>File da riprodurre</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>Sorgente</translation>
    </message>
    <message>
        <source>The virtual cube, in process; motion:</source>
        <translation>Il cubo virtuale, nel processo; moto:</translation>
    </message>
    <message>
        <source>Motion of the demo cube: static for characterization, flight to watch it move</source>
        <translation>Moto del cubo dimostrativo: statico per la caratterizzazione, volo per vederlo muoversi</translation>
    </message>
    <message>
        <source>static</source>
        <translation>statico</translation>
    </message>
    <message>
        <source>turntable</source>
        <translation>tavola rotante</translation>
    </message>
    <message>
        <source>tumble</source>
        <translation>capriola</translation>
    </message>
    <message>
        <source>flight</source>
        <translation>volo</translation>
    </message>
    <message>
        <source>Pick a port or type a path (e.g. a pty link from rimu simulate --pty)</source>
        <translation>Scegli una porta o scrivi un percorso (es. il link pty di rimu simulate --pty)</translation>
    </message>
    <message>
        <source>Refresh</source>
        <translation>Aggiorna</translation>
    </message>
    <message>
        <source>Reconnect when the device comes back</source>
        <translation>Riconnetti quando il dispositivo torna</translation>
    </message>
    <message>
        <source>RIMU recording (.bin)</source>
        <translation>Registrazione RIMU (.bin)</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>Sfoglia...</translation>
    </message>
    <message>
        <source>Replay a recording</source>
        <translation>Riproduci una registrazione</translation>
    </message>
    <message>
        <source>RIMU recordings (*.bin *.rimu);;All files (*)</source>
        <translation>Registrazioni RIMU (*.bin *.rimu);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>Speed</source>
        <translation>Velocità</translation>
    </message>
    <message>
        <source>Connect</source>
        <translation>Connetti</translation>
    </message>
    <message>
        <source>State</source>
        <translation>Stato</translation>
    </message>
    <message>
        <source>Firmware</source>
        <translation>Firmware</translation>
    </message>
    <message>
        <source>Device</source>
        <translation>Dispositivo</translation>
    </message>
    <message>
        <source>Boards</source>
        <translation>Schede</translation>
    </message>
    <message>
        <source>Rate</source>
        <translation>Frequenza</translation>
    </message>
    <message>
        <source>References</source>
        <translation>Riferimenti</translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation>Disconnetti</translation>
    </message>
    <message>
        <source>%1 Hz%2</source>
        <translation>%1 Hz%2</translation>
    </message>
    <message>
        <source>, stopped</source>
        <translation>, fermo</translation>
    </message>
    <message>
        <source>STIM300 (acc %1 g)</source>
        <translation>STIM300 (acc %1 g)</translation>
    </message>
    <message>
        <source>AHRS %1 Hz</source>
        <translation>AHRS %1 Hz</translation>
    </message>
    <message>
        <source>none</source>
        <translation>nessuno</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pausa</translation>
    </message>
    <message>
        <source>as fast as possible</source>
        <translation>alla massima velocità</translation>
    </message>
    <message>
        <source>Drag to seek (device time)</source>
        <translation>Trascina per spostarti (tempo del dispositivo)</translation>
    </message>
    <message>
        <source>Fusion</source>
        <translation>Fusione</translation>
    </message>
    <message>
        <source>Calibration</source>
        <translation>Calibrazione</translation>
    </message>
    <message>
        <source>%1, %2 boards</source>
        <translation>%1, %2 schede</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Riproduci</translation>
    </message>
    <message>
        <source>%1 s of %2 s (device time)</source>
        <translation>%1 s di %2 s (tempo del dispositivo)</translation>
    </message>
    <message>
        <source>equal weights (no table yet)</source>
        <translation>pesi uguali (ancora nessuna tabella)</translation>
    </message>
    <message>
        <source>%1, %2 boards, latencies applied: live data %3 ms behind</source>
        <translation>%1, %2 schede, latenze applicate: dati dal vivo in ritardo di %3 ms</translation>
    </message>
    <message>
        <source>Each board is shifted by its calibrated latency; the live view, the fused channels and every view lag the device by the largest latency, %1 ms.</source>
        <translation>Ogni scheda è spostata della sua latenza calibrata; la vista dal vivo, i canali fusi e ogni vista sono in ritardo sul dispositivo della latenza più grande, %1 ms.</translation>
    </message>
    <message>
        <source>Play again</source>
        <translation>Riproduci di nuovo</translation>
    </message>
    <message>
        <source>The end of the file: play it again from the beginning, or drag the slider to seek</source>
        <translation>Fine del file: riproducilo di nuovo dall&apos;inizio, o trascina il cursore per spostarti</translation>
    </message>
    <message>
        <source>%1 s of %2 s (device time), end of file</source>
        <translation>%1 s di %2 s (tempo del dispositivo), fine del file</translation>
    </message>
    <message>
        <source>idle</source>
        <translation>inattivo</translation>
    </message>
    <message>
        <source>connecting</source>
        <translation>connessione</translation>
    </message>
    <message>
        <source>streaming</source>
        <translation>in trasmissione</translation>
    </message>
    <message>
        <source>finished</source>
        <translation>terminato</translation>
    </message>
    <message>
        <source>failed</source>
        <translation>fallito</translation>
    </message>
</context>
<context>
    <name>rimu::station::HealthPanel</name>
    <message>
        <source>Samples</source>
        <translation>Campioni</translation>
    </message>
    <message>
        <source>Errors</source>
        <translation>Errori</translation>
    </message>
    <message>
        <source>Status</source>
        <translation>Stato</translation>
    </message>
    <message>
        <source>ERROR</source>
        <translation>ERRORE</translation>
    </message>
    <message>
        <source>ok</source>
        <translation>regolare</translation>
    </message>
    <message>
        <source>frames %1 · CRC errors %2 · gaps %3 (lost %4) · skipped bytes %5 · malformed %6&lt;br&gt;STIM300 %7 · AHRS %8 · device time %9 s</source>
        <translation>frame %1 · errori CRC %2 · buchi %3 (persi %4) · byte saltati %5 · malformati %6&lt;br&gt;STIM300 %7 · AHRS %8 · tempo dispositivo %9 s</translation>
    </message>
    <message>
        <source>&lt;br&gt;first problem: %1</source>
        <translation>&lt;br&gt;primo problema: %1</translation>
    </message>
    <message>
        <source>in (%1 events, last %2)</source>
        <translation>inclusa (%1 eventi, ultimo %2)</translation>
    </message>
    <message>
        <source>Hz</source>
        <translation>Hz</translation>
    </message>
    <message>
        <source>°C</source>
        <translation>°C</translation>
    </message>
    <message>
        <source>Frames per second of device time in which the board answered</source>
        <translation>Frame al secondo (tempo del dispositivo) in cui la scheda ha risposto</translation>
    </message>
    <message>
        <source>Frames in which the board answered</source>
        <translation>Frame in cui la scheda ha risposto</translation>
    </message>
    <message>
        <source>Frames in which the board reported an error</source>
        <translation>Frame in cui la scheda ha segnalato un errore</translation>
    </message>
    <message>
        <source>Board temperature [°C]</source>
        <translation>Temperatura della scheda [°C]</translation>
    </message>
    <message>
        <source>ok, ERROR (the board reports an error), no data (nothing for 2 s), paused (replay), or the axes the fault detector keeps out of the fusion</source>
        <translation>ok, ERRORE (la scheda segnala un errore), nessun dato (niente per 2 s), in pausa (riproduzione), oppure gli assi che il rilevatore di guasti tiene fuori dalla fusione</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>%1 min</source>
        <translation>%1 min</translation>
    </message>
    <message>
        <source>1 axis out: %1 (%2 events)</source>
        <translation>1 asse escluso: %1 (%2 eventi)</translation>
    </message>
    <message>
        <source>%3 axes out: %1 (%2 events)</source>
        <translation>%3 assi esclusi: %1 (%2 eventi)</translation>
    </message>
    <message>
        <source>no data</source>
        <translation>nessun dato</translation>
    </message>
    <message>
        <source>The last sample of this board arrived at %1, %2 ago.</source>
        <translation>L&apos;ultimo campione di questa scheda è arrivato alle %1, %2 fa.</translation>
    </message>
    <message>
        <source>paused</source>
        <translation>in pausa</translation>
    </message>
    <message>
        <source>1 axis out</source>
        <translation>1 asse escluso</translation>
    </message>
    <message>
        <source>%1 axes out</source>
        <translation>%1 assi esclusi</translation>
    </message>
    <message>
        <source>Isolation: %1</source>
        <translation>Isolamento: %1</translation>
    </message>
    <message>
        <source>No data since %1 (%2): %3</source>
        <translation>Nessun dato dalle %1 (%2): %3</translation>
    </message>
</context>
<context>
    <name>rimu::station::MainWindow</name>
    <message>
        <source>RIMU Station</source>
        <translation>RIMU Station</translation>
    </message>
    <message>
        <source>&amp;Live</source>
        <translation>&amp;Dal vivo</translation>
    </message>
    <message>
        <source>&amp;Characterization</source>
        <translation>&amp;Caratterizzazione</translation>
    </message>
    <message>
        <source>&amp;Weights</source>
        <translation>&amp;Pesi</translation>
    </message>
    <message>
        <source>&amp;PSD</source>
        <translation>P&amp;SD</translation>
    </message>
    <message>
        <source>not connected to a device</source>
        <translation>non connesso a un dispositivo</translation>
    </message>
    <message>
        <source>Weights uploaded and verified.</source>
        <translation>Pesi caricati e verificati.</translation>
    </message>
    <message>
        <source>Weight upload failed: %1</source>
        <translation>Caricamento dei pesi non riuscito: %1</translation>
    </message>
    <message>
        <source>Characterization stopped.</source>
        <translation>Caratterizzazione fermata.</translation>
    </message>
    <message>
        <source>Device</source>
        <translation>Dispositivo</translation>
    </message>
    <message>
        <source>Health</source>
        <translation>Stato di salute</translation>
    </message>
    <message>
        <source>Not connected. Choose a source in the device panel.</source>
        <translation>Non connesso. Scegli una sorgente nel pannello dispositivo.</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;File</translation>
    </message>
    <message>
        <source>&amp;Connect / disconnect</source>
        <translation>&amp;Connetti / disconnetti</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Esci</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Vista</translation>
    </message>
    <message>
        <source>&amp;Pause live view</source>
        <translation>&amp;Pausa della vista dal vivo</translation>
    </message>
    <message>
        <source>Live &amp;plots</source>
        <translation>&amp;Grafici dal vivo</translation>
    </message>
    <message>
        <source>Computing the noise parameters of the session…</source>
        <translation>Calcolo dei parametri di rumore della sessione…</translation>
    </message>
    <message>
        <source>Cannot compute weights: %1</source>
        <translation>Impossibile calcolare i pesi: %1</translation>
    </message>
    <message>
        <source>Weights computed from %1 boards.</source>
        <translation>Pesi calcolati da %1 schede.</translation>
    </message>
    <message>
        <source>Cannot start the characterization: %1</source>
        <translation>Impossibile avviare la caratterizzazione: %1</translation>
    </message>
    <message>
        <source>Characterization started: %1 h of Allan data after warm-up.</source>
        <translation>Caratterizzazione avviata: %1 h di dati Allan dopo il riscaldamento.</translation>
    </message>
    <message>
        <source>&amp;Attitude</source>
        <translation>&amp;Assetto</translation>
    </message>
    <message>
        <source>Open &amp;log</source>
        <translation>Apri il &amp;log</translation>
    </message>
    <message>
        <source>No log file: messages go to standard error only.</source>
        <translation>Nessun file di log: i messaggi vanno solo sullo standard error.</translation>
    </message>
    <message>
        <source>Cannot open the log with a desktop program; it is %1</source>
        <translation>Impossibile aprire il log con un programma del desktop; si trova in %1</translation>
    </message>
    <message>
        <source>Log: %1</source>
        <translation>Log: %1</translation>
    </message>
    <message>
        <source>Ca&amp;talog</source>
        <translation>Ca&amp;talogo</translation>
    </message>
    <message>
        <source>&amp;Magnetometer</source>
        <translation>&amp;Magnetometro</translation>
    </message>
    <message>
        <source>&amp;Tools</source>
        <translation>St&amp;rumenti</translation>
    </message>
    <message>
        <source>Check &amp;mounting and axis signs…</source>
        <translation>Verifica &amp;montaggio e segni degli assi…</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Annulla</translation>
    </message>
    <message>
        <source>Compute weights</source>
        <translation>Calcola i pesi</translation>
    </message>
    <message>
        <source>Computing weights was cancelled; the weight table is unchanged.</source>
        <translation>Calcolo dei pesi annullato; la tabella dei pesi è invariata.</translation>
    </message>
    <message>
        <source>Computing the noise parameters of the session: channel %1 of %2…</source>
        <translation>Calcolo dei parametri di rumore della sessione: canale %1 di %2…</translation>
    </message>
    <message>
        <source>Compare with device: not connected to a device.</source>
        <translation>Confronto con il dispositivo: nessun dispositivo collegato.</translation>
    </message>
    <message>
        <source>Reading the device&apos;s weights failed: %1</source>
        <translation>Lettura dei pesi del dispositivo non riuscita: %1</translation>
    </message>
    <message>
        <source>The device holds no weight table (READ_WEIGHTS answered 0 bytes): upload one first.</source>
        <translation>Il dispositivo non contiene una tabella dei pesi (READ_WEIGHTS ha risposto 0 byte): caricane prima una.</translation>
    </message>
    <message>
        <source>The device&apos;s weight table (%1 bytes) is not valid: %2</source>
        <translation>La tabella dei pesi del dispositivo (%1 byte) non è valida: %2</translation>
    </message>
    <message>
        <source>the device&apos;s table (%1 bytes)</source>
        <translation>la tabella del dispositivo (%1 byte)</translation>
    </message>
    <message>
        <source>Reading the catalog&apos;s weight tables…</source>
        <translation>Lettura delle tabelle dei pesi del catalogo…</translation>
    </message>
    <message>
        <source>Compare with catalog: %1</source>
        <translation>Confronto con il catalogo: %1</translation>
    </message>
    <message>
        <source>Compare with catalog: no batch in %1 has a weight table (import one with rimu catalog import W.json --batch NAME, or import a session with its weights in the Catalog tab).</source>
        <translation>Confronto con il catalogo: nessun lotto in %1 ha una tabella dei pesi (importane una con rimu catalog import W.json --batch NOME, o importa una sessione con i suoi pesi nella scheda Catalogo).</translation>
    </message>
    <message>
        <source>%1 (weight table v%2)</source>
        <translation>%1 (tabella dei pesi v%2)</translation>
    </message>
    <message>
        <source>Compare with catalog: batch %1 has no weight table.</source>
        <translation>Confronto con il catalogo: il lotto %1 non ha una tabella dei pesi.</translation>
    </message>
    <message>
        <source>Compare with catalog</source>
        <translation>Confronta con il catalogo</translation>
    </message>
    <message>
        <source>The newest weight table of batch:</source>
        <translation>La tabella dei pesi più recente del lotto:</translation>
    </message>
    <message>
        <source>Compare with catalog: nothing chosen.</source>
        <translation>Confronto con il catalogo: nessuna scelta.</translation>
    </message>
    <message>
        <source>catalog batch %1, weight table v%2</source>
        <translation>lotto %1 del catalogo, tabella dei pesi v%2</translation>
    </message>
</context>
<context>
    <name>rimu::station::MountingWizard</name>
    <message>
        <source>Step %1 of 3: turn about %2</source>
        <translation>Passo %1 di 3: ruota attorno a %2</translation>
    </message>
    <message>
        <source>Hold the cube still, then turn it about body %1 by about 90° (right hand: thumb along %1, the fingers show the turn) and hold it still again.</source>
        <translation>Tieni fermo il cubo, poi ruotalo attorno all&apos;asse %1 del corpo di circa 90° (mano destra: pollice lungo %1, le dita indicano la rotazione) e tienilo di nuovo fermo.</translation>
    </message>
    <message>
        <source>Done: %1° about +%2</source>
        <translation>Fatto: %1° attorno a +%2</translation>
    </message>
    <message>
        <source>Waiting for data from the device…</source>
        <translation>In attesa di dati dal dispositivo…</translation>
    </message>
    <message>
        <source>Hold the cube still…</source>
        <translation>Tieni fermo il cubo…</translation>
    </message>
    <message>
        <source>Still. Turn about +%1 now.</source>
        <translation>Fermo. Ora ruota attorno a +%1.</translation>
    </message>
    <message>
        <source>Turning: %1° (x %2°, y %3°, z %4°)</source>
        <translation>Rotazione: %1° (x %2°, y %3°, z %4°)</translation>
    </message>
    <message>
        <source>Check mounting and axis signs</source>
        <translation>Verifica montaggio e segni degli assi</translation>
    </message>
    <message>
        <source>Mounting and axis-sign check</source>
        <translation>Verifica del montaggio e dei segni degli assi</translation>
    </message>
    <message>
        <source>Result</source>
        <translation>Risultato</translation>
    </message>
    <message>
        <source>Board</source>
        <translation>Scheda</translation>
    </message>
    <message>
        <source>Verdict</source>
        <translation>Esito</translation>
    </message>
    <message>
        <source>Gyro</source>
        <translation>Giroscopio</translation>
    </message>
    <message>
        <source>Accelerometer</source>
        <translation>Accelerometro</translation>
    </message>
    <message>
        <source>Magnetometer</source>
        <translation>Magnetometro</translation>
    </message>
    <message>
        <source>expected (sensor → body):
%1
measured:
%2
worst angle %3°</source>
        <translation>atteso (sensore → corpo):
%1
misurato:
%2
angolo peggiore %3°</translation>
    </message>
    <message>
        <source>The check did not finish.</source>
        <translation>La verifica non è terminata.</translation>
    </message>
    <message>
        <source>Every board matches its mounting (%1 boards). Hover a cell for the expected and measured rotation matrices.</source>
        <translation>Ogni scheda corrisponde al suo montaggio (%1 schede). Passa sopra una cella per le matrici di rotazione attesa e misurata.</translation>
    </message>
    <message>
        <source>%1 of %2 boards do not match their mounting. Hover a cell for the expected and measured rotation matrices.</source>
        <translation>%1 schede su %2 non corrispondono al loro montaggio. Passa sopra una cella per le matrici di rotazione attesa e misurata.</translation>
    </message>
    <message>
        <source>This check turns the cube about body +X, +Y and +Z in turn (body frame: x forward, y right, z down) and compares every board&apos;s gyro, accelerometer and magnetometer with the mounting the device reports (its faces in DEVICE_INFO).

Hold the cube still for a second before and after each turn. Turn by about 90° (at least 45°). The check watches the stream from the moment this window opens: every turn it finds counts, in any order, also while you read this page; turns about another axis are ignored and shown.

On the demo device, start it with --profile turntable: it turns about x, y and z by itself.</source>
        <translation>Questa verifica ruota il cubo attorno agli assi +X, +Y e +Z del corpo, uno alla volta (sistema corpo: x avanti, y a destra, z in basso) e confronta giroscopio, accelerometro e magnetometro di ogni scheda con il montaggio dichiarato dal dispositivo (le sue facce in DEVICE_INFO).

Tieni fermo il cubo per un secondo prima e dopo ogni rotazione. Ruota di circa 90° (almeno 45°). La verifica osserva il flusso dal momento in cui questa finestra si apre: ogni rotazione che trova conta, in qualsiasi ordine, anche mentre leggi questa pagina; le rotazioni attorno a un altro asse vengono ignorate e mostrate.

Sul dispositivo demo, avvialo con --profile turntable: ruota da solo attorno a x, y e z.</translation>
    </message>
</context>
<context>
    <name>rimu::station::SessionControls</name>
    <message>
        <source>&amp;Record…</source>
        <translation>&amp;Registra…</translation>
    </message>
    <message>
        <source>Record the raw stream to a new session directory (Ctrl+R)</source>
        <translation>Registra il flusso grezzo in una nuova cartella di sessione (Ctrl+R)</translation>
    </message>
    <message>
        <source>Load &amp;calibration…</source>
        <translation>Carica &amp;calibrazione…</translation>
    </message>
    <message>
        <source>Remove calibration</source>
        <translation>Rimuovi calibrazione</translation>
    </message>
    <message>
        <source>Session</source>
        <translation>Sessione</translation>
    </message>
    <message>
        <source>Flight note: type and press Enter to mark (Ctrl+M)</source>
        <translation>Nota di volo: scrivi e premi Invio per marcare (Ctrl+M)</translation>
    </message>
    <message>
        <source>&amp;Mark</source>
        <translation>&amp;Marca</translation>
    </message>
    <message>
        <source>Type a flight note stamped with the device and host time (Ctrl+M)</source>
        <translation>Scrivi una nota di volo con il tempo del dispositivo e del computer (Ctrl+M)</translation>
    </message>
    <message>
        <source>Annotations</source>
        <translation>Annotazioni</translation>
    </message>
    <message>
        <source>New session directory</source>
        <translation>Nuova cartella di sessione</translation>
    </message>
    <message>
        <source>Stop &amp;recording</source>
        <translation>Ferma &amp;registrazione</translation>
    </message>
    <message>
        <source>not recording (error)</source>
        <translation>registrazione ferma (errore)</translation>
    </message>
    <message>
        <source>cannot open %1: %2</source>
        <translation>impossibile aprire %1: %2</translation>
    </message>
    <message>
        <source>Calibration %1 loaded: %2 boards.</source>
        <translation>Calibrazione %1 caricata: %2 schede.</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>Cannot load the calibration: %1</source>
        <translation>Impossibile caricare la calibrazione: %1</translation>
    </message>
    <message>
        <source>Load a board calibration</source>
        <translation>Carica una calibrazione delle schede</translation>
    </message>
    <message>
        <source>Calibrations (*.json);;All files (*)</source>
        <translation>Calibrazioni (*.json);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>Calibration removed: raw board values.</source>
        <translation>Calibrazione rimossa: valori grezzi delle schede.</translation>
    </message>
    <message>
        <source>t = %1 s · %2 · %3%4</source>
        <translation>t = %1 s · %2 · %3%4</translation>
    </message>
    <message>
        <source> (recorded)</source>
        <translation> (registrata)</translation>
    </message>
    <message>
        <source>● REC %1 · %2</source>
        <translation>● REG %1 · %2</translation>
    </message>
    <message>
        <source>weights view table (%1)</source>
        <translation>tabella della vista pesi (%1)</translation>
    </message>
    <message>
        <source>Edit…</source>
        <translation>Modifica…</translation>
    </message>
    <message>
        <source>Change the selected note&apos;s text (double click does the same)</source>
        <translation>Cambia il testo della nota selezionata (lo stesso con un doppio clic)</translation>
    </message>
    <message>
        <source>Delete</source>
        <translation>Elimina</translation>
    </message>
    <message>
        <source>Remove the selected note (Del)</source>
        <translation>Rimuove la nota selezionata (Canc)</translation>
    </message>
    <message>
        <source> (edited)</source>
        <translation> (modificata)</translation>
    </message>
    <message>
        <source>A note of the replayed session: it stays as recorded</source>
        <translation>Una nota della sessione riprodotta: resta come registrata</translation>
    </message>
    <message>
        <source>Edit note</source>
        <translation>Modifica nota</translation>
    </message>
    <message>
        <source>Note:</source>
        <translation>Nota:</translation>
    </message>
    <message>
        <source>The notes of a replayed session stay as recorded.</source>
        <translation>Le note di una sessione riprodotta restano come registrate.</translation>
    </message>
    <message>
        <source>Note changed; the recording keeps what was typed and the correction.</source>
        <translation>Nota modificata; la registrazione conserva il testo digitato e la correzione.</translation>
    </message>
    <message>
        <source>Note changed on screen (it is in no open recording).</source>
        <translation>Nota modificata sullo schermo (non è in nessuna registrazione aperta).</translation>
    </message>
    <message>
        <source>Note deleted; the recording keeps it with a deletion record.</source>
        <translation>Nota eliminata; la registrazione la conserva con un record di eliminazione.</translation>
    </message>
    <message>
        <source>Note deleted (it was in no open recording).</source>
        <translation>Nota eliminata (non era in nessuna registrazione aperta).</translation>
    </message>
    <message>
        <source>Board latencies are applied: the live data lag the device by up to %1 ms.</source>
        <translation>Le latenze delle schede sono applicate: i dati dal vivo sono in ritardo sul dispositivo fino a %1 ms.</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::AttitudeIndicator</name>
    <message>
        <source>no attitude</source>
        <translation>nessun assetto</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::AttitudeView</name>
    <message>
        <source>Source</source>
        <translation>Sorgente</translation>
    </message>
    <message>
        <source>fused</source>
        <translation>fusa</translation>
    </message>
    <message>
        <source>fused: the weights view&apos;s table, else equal weights; bN: one board; stim: the STIM300 (no magnetometer: heading from the gyro only)</source>
        <translation>fusa: la tabella della vista pesi, altrimenti pesi uguali; bN: una sola scheda; stim: lo STIM300 (senza magnetometro: prua dal solo giroscopio)</translation>
    </message>
    <message>
        <source>Latitude</source>
        <translation>Latitudine</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>sconosciuta</translation>
    </message>
    <message>
        <source>Latitude [deg, north positive]: Earth-rate compensation and WGS-84 gravity; unknown: neither</source>
        <translation>Latitudine [deg, positiva a nord]: compensazione della rotazione terrestre e gravità WGS-84; sconosciuta: nessuna delle due</translation>
    </message>
    <message>
        <source>Declination</source>
        <translation>Declinazione</translation>
    </message>
    <message>
        <source>Magnetic declination [deg, east positive]</source>
        <translation>Declinazione magnetica [deg, positiva a est]</translation>
    </message>
    <message>
        <source>Mag. calibration…</source>
        <translation>Calibrazione mag.…</translation>
    </message>
    <message>
        <source>Load a magnetometer calibration (the JSON of rimu magcal --out); cancel to clear it</source>
        <translation>Carica una calibrazione del magnetometro (il JSON di rimu magcal --out); annulla per rimuoverla</translation>
    </message>
    <message>
        <source>no mag. calibration</source>
        <translation>nessuna calibrazione mag.</translation>
    </message>
    <message>
        <source>Reset</source>
        <translation>Reimposta</translation>
    </message>
    <message>
        <source>Restart the filters and the statistics (takes the weights view&apos;s table now)</source>
        <translation>Riavvia i filtri e le statistiche (adotta ora la tabella della vista pesi)</translation>
    </message>
    <message>
        <source>Plot</source>
        <translation>Grafico</translation>
    </message>
    <message>
        <source>1 min</source>
        <translation>1 min</translation>
    </message>
    <message>
        <source>5 min</source>
        <translation>5 min</translation>
    </message>
    <message>
        <source>30 min</source>
        <translation>30 min</translation>
    </message>
    <message>
        <source>all kept</source>
        <translation>tutti i dati conservati</translation>
    </message>
    <message>
        <source>Windows</source>
        <translation>Finestre</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>Heading</source>
        <translation>Prua</translation>
    </message>
    <message>
        <source>Pitch</source>
        <translation>Beccheggio</translation>
    </message>
    <message>
        <source>Roll</source>
        <translation>Rollio</translation>
    </message>
    <message>
        <source>device time [s]</source>
        <translation>tempo del dispositivo [s]</translation>
    </message>
    <message>
        <source>angle [deg]</source>
        <translation>angolo [deg]</translation>
    </message>
    <message>
        <source>ESKF − reference</source>
        <translation>ESKF − riferimento</translation>
    </message>
    <message>
        <source>difference [deg]</source>
        <translation>differenza [deg]</translation>
    </message>
    <message>
        <source>n</source>
        <translation>n</translation>
    </message>
    <message>
        <source>RMSE [deg]</source>
        <translation>RMSE [deg]</translation>
    </message>
    <message>
        <source>mean [deg]</source>
        <translation>media [deg]</translation>
    </message>
    <message>
        <source>STD [deg]</source>
        <translation>dev. std [deg]</translation>
    </message>
    <message>
        <source>max |d| [deg]</source>
        <translation>max |d| [deg]</translation>
    </message>
    <message>
        <source>trend ESKF [mdeg/s]</source>
        <translation>tendenza ESKF [mdeg/s]</translation>
    </message>
    <message>
        <source>trend reference [mdeg/s]</source>
        <translation>tendenza riferimento [mdeg/s]</translation>
    </message>
    <message>
        <source>Statistics</source>
        <translation>Statistiche</translation>
    </message>
    <message>
        <source>window [s]</source>
        <translation>finestra [s]</translation>
    </message>
    <message>
        <source>heading mean [deg]</source>
        <translation>media prua [deg]</translation>
    </message>
    <message>
        <source>heading STD [deg]</source>
        <translation>dev. std prua [deg]</translation>
    </message>
    <message>
        <source>pitch mean [deg]</source>
        <translation>media beccheggio [deg]</translation>
    </message>
    <message>
        <source>pitch STD [deg]</source>
        <translation>dev. std beccheggio [deg]</translation>
    </message>
    <message>
        <source>roll mean [deg]</source>
        <translation>media rollio [deg]</translation>
    </message>
    <message>
        <source>roll STD [deg]</source>
        <translation>dev. std rollio [deg]</translation>
    </message>
    <message>
        <source>Error distribution</source>
        <translation>Distribuzione dell&apos;errore</translation>
    </message>
    <message>
        <source>ESKF − reference [deg]</source>
        <translation>ESKF − riferimento [deg]</translation>
    </message>
    <message>
        <source>share [%]</source>
        <translation>quota [%]</translation>
    </message>
    <message>
        <source>heading RMSE [deg]</source>
        <translation>RMSE prua [deg]</translation>
    </message>
    <message>
        <source>pitch RMSE [deg]</source>
        <translation>RMSE beccheggio [deg]</translation>
    </message>
    <message>
        <source>roll RMSE [deg]</source>
        <translation>RMSE rollio [deg]</translation>
    </message>
    <message>
        <source>Distribution</source>
        <translation>Distribuzione</translation>
    </message>
    <message>
        <source>Magnetometer calibration</source>
        <translation>Calibrazione del magnetometro</translation>
    </message>
    <message>
        <source>Calibration (*.json);;All files (*)</source>
        <translation>Calibrazione (*.json);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>mag. calibration: %1</source>
        <translation>calibrazione mag.: %1</translation>
    </message>
    <message>
        <source>Waiting for data: connect a source in the device panel.</source>
        <translation>In attesa di dati: connetti una sorgente nel pannello dispositivo.</translation>
    </message>
    <message>
        <source>Source %1 is not in the stream: choose another.</source>
        <translation>La sorgente %1 non è nel flusso: scegline un&apos;altra.</translation>
    </message>
    <message>
        <source>Initialising the filter on %1…</source>
        <translation>Inizializzazione del filtro su %1…</translation>
    </message>
    <message>
        <source>No AHRS in the stream: the %1 estimate runs, but there is no reference to compare it with.</source>
        <translation>Nessun AHRS nel flusso: la stima %1 è in corso, ma non c&apos;è un riferimento con cui confrontarla.</translation>
    </message>
    <message>
        <source>%1 against the AHRS: %2 samples over %3 s.</source>
        <translation>%1 rispetto all&apos;AHRS: %2 campioni su %3 s.</translation>
    </message>
    <message>
        <source>Fused with %1.</source>
        <translation>Fusione con %1.</translation>
    </message>
    <message>
        <source>Not run: %1</source>
        <translation>Non eseguito: %1</translation>
    </message>
    <message>
        <source>no estimate against the reference yet</source>
        <translation>ancora nessuna stima rispetto al riferimento</translation>
    </message>
    <message>
        <source>ESKF (%1)</source>
        <translation>ESKF (%1)</translation>
    </message>
    <message>
        <source>AHRS</source>
        <translation>AHRS</translation>
    </message>
    <message>
        <source>heading</source>
        <translation>prua</translation>
    </message>
    <message>
        <source>pitch</source>
        <translation>beccheggio</translation>
    </message>
    <message>
        <source>roll</source>
        <translation>rollio</translation>
    </message>
    <message>
        <source>Constant heading offset (ESKF − reference): %1 deg over %2 s kept.</source>
        <translation>Scostamento costante di prua (ESKF − riferimento): %1 deg sui %2 s conservati.</translation>
    </message>
    <message>
        <source>Constant heading offset: no comparison yet.</source>
        <translation>Scostamento costante di prua: ancora nessun confronto.</translation>
    </message>
    <message>
        <source>Best board: not known yet.</source>
        <translation>Scheda migliore: non ancora nota.</translation>
    </message>
    <message>
        <source>Best board: %1, the lowest gyro white noise N in the weights table (%2 deg/sqrt(h)).</source>
        <translation>Scheda migliore: %1, con il rumore bianco N del giroscopio più basso nella tabella dei pesi (%2 deg/sqrt(h)).</translation>
    </message>
    <message>
        <source>Best board: %1, the lowest heading RMSE against the reference so far (no weights table: chosen after the fact, so its figure is optimistic).</source>
        <translation>Scheda migliore: %1, con l&apos;RMSE di prua più basso finora rispetto al riferimento (nessuna tabella dei pesi: scelta a posteriori, quindi il suo valore è ottimistico).</translation>
    </message>
    <message>
        <source>weighted fused</source>
        <translation>fusa pesata</translation>
    </message>
    <message>
        <source>mean fused</source>
        <translation>fusa a pesi uguali</translation>
    </message>
    <message>
        <source>%1 (best board)</source>
        <translation>%1 (scheda migliore)</translation>
    </message>
    <message>
        <source>no comparison yet</source>
        <translation>ancora nessun confronto</translation>
    </message>
    <message>
        <source>Align time</source>
        <translation>Allinea il tempo</translation>
    </message>
    <message>
        <source>Compare the reference with the estimate of the instant it describes: its delay (filter and link latency) estimated by cross-correlation of the angle rates while the cube moves, re-estimated every 5 s</source>
        <translation>Confronta il riferimento con la stima dell&apos;istante che descrive: il suo ritardo (latenza del filtro e del collegamento) stimato per correlazione incrociata delle velocità angolari mentre il cubo si muove, ristimato ogni 5 s</translation>
    </message>
    <message>
        <source>Time alignment off: the reference is compared at its own time stamps.</source>
        <translation>Allineamento temporale disattivato: il riferimento è confrontato ai propri istanti.</translation>
    </message>
    <message>
        <source>Reference delay %1 ms behind the estimate, removed before comparing (%2).</source>
        <translation>Ritardo del riferimento %1 ms rispetto alla stima, rimosso prima del confronto (%2).</translation>
    </message>
    <message>
        <source>Reference delay: not estimated yet.</source>
        <translation>Ritardo del riferimento: non ancora stimato.</translation>
    </message>
    <message>
        <source>Reference delay: not estimated yet (%1).</source>
        <translation>Ritardo del riferimento: non ancora stimato (%1).</translation>
    </message>
    <message>
        <source>[deg]</source>
        <translation>[gradi]</translation>
    </message>
    <message>
        <source>ESKF</source>
        <translation>ESKF</translation>
    </message>
    <message>
        <source>bias [deg/s]</source>
        <translation>bias [deg/s]</translation>
    </message>
    <message>
        <source>Fused with equal weights (no weight table yet).</source>
        <translation>Fusione con pesi uguali (ancora nessuna tabella dei pesi).</translation>
    </message>
    <message>
        <source>Smooth the recording</source>
        <translation>Smussa la registrazione</translation>
    </message>
    <message>
        <source>Replayed sessions: run the source&apos;s filter over the whole recording and then the smoother backwards (rimu attitude --smooth), and compare both with the AHRS</source>
        <translation>Sessioni riprodotte: esegue il filtro della sorgente su tutta la registrazione e poi lo smoother all&apos;indietro (rimu attitude --smooth), e confronta entrambi con l&apos;AHRS</translation>
    </message>
    <message>
        <source>Smoothing %1…</source>
        <translation>Smoothing di %1…</translation>
    </message>
    <message>
        <source>Smoothing %1 failed: %2</source>
        <translation>Smoothing di %1 non riuscito: %2</translation>
    </message>
    <message>
        <source>heading %1°, pitch %2°, roll %3°</source>
        <translation>prua %1°, beccheggio %2°, rollio %3°</translation>
    </message>
    <message>
        <source>%1 against its AHRS (%2 samples), RMSE: smoothed %3; online %4.</source>
        <translation>%1 rispetto al suo AHRS (%2 campioni), RMSE: smussato %3; in linea %4.</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::CharacterizationView</name>
    <message>
        <source>Start session</source>
        <translation>Avvia sessione</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Ferma</translation>
    </message>
    <message>
        <source> h</source>
        <translation> h</translation>
    </message>
    <message>
        <source>Allan data wanted after warm-up, in hours of device time</source>
        <translation>Dati Allan voluti dopo il riscaldamento, in ore di tempo del dispositivo</translation>
    </message>
    <message>
        <source>Skip warm-up</source>
        <translation>Salta il riscaldamento</translation>
    </message>
    <message>
        <source>Compute weights →</source>
        <translation>Calcola i pesi →</translation>
    </message>
    <message>
        <source>Duration</source>
        <translation>Durata</translation>
    </message>
    <message>
        <source>No session</source>
        <translation>Nessuna sessione</translation>
    </message>
    <message>
        <source>Gyroscope</source>
        <translation>Giroscopio</translation>
    </message>
    <message>
        <source>Accelerometer</source>
        <translation>Accelerometro</translation>
    </message>
    <message>
        <source>Sensor</source>
        <translation>Sensore</translation>
    </message>
    <message>
        <source>Axis</source>
        <translation>Asse</translation>
    </message>
    <message>
        <source>Slope markers on</source>
        <translation>Marcatori di pendenza su</translation>
    </message>
    <message>
        <source>τ [s]</source>
        <translation>τ [s]</translation>
    </message>
    <message>
        <source>Allan deviation [SI]</source>
        <translation>Deviazione di Allan [SI]</translation>
    </message>
    <message>
        <source>Overlapping Allan deviation</source>
        <translation>Deviazione di Allan sovrapposta</translation>
    </message>
    <message>
        <source>Start a session to see the curves</source>
        <translation>Avvia una sessione per vedere le curve</translation>
    </message>
    <message>
        <source>Slope markers (drag the points on the plot)</source>
        <translation>Marcatori di pendenza (trascina i punti sul grafico)</translation>
    </message>
    <message>
        <source>Term</source>
        <translation>Termine</translation>
    </message>
    <message>
        <source>Slope</source>
        <translation>Pendenza</translation>
    </message>
    <message>
        <source>τ region [s]</source>
        <translation>Regione di τ [s]</translation>
    </message>
    <message>
        <source>Value</source>
        <translation>Valore</translation>
    </message>
    <message>
        <source>Interval</source>
        <translation>Intervallo</translation>
    </message>
    <message>
        <source>Unit</source>
        <translation>Unità</translation>
    </message>
    <message>
        <source>Noise parameters (IEEE 952 fit, 68.3 % intervals)</source>
        <translation>Parametri di rumore (fit IEEE 952, intervalli al 68,3 %)</translation>
    </message>
    <message>
        <source>device time [s]</source>
        <translation>tempo del dispositivo [s]</translation>
    </message>
    <message>
        <source>temperature [°C]</source>
        <translation>temperatura [°C]</translation>
    </message>
    <message>
        <source>Board temperatures</source>
        <translation>Temperature delle schede</translation>
    </message>
    <message>
        <source>Waiting for the device…</source>
        <translation>In attesa del dispositivo…</translation>
    </message>
    <message>
        <source>Warming up: %1</source>
        <translation>Riscaldamento: %1</translation>
    </message>
    <message>
        <source>Measuring %1 of %2 (%3 %) — ETA %4</source>
        <translation>Misura %1 di %2 (%3 %) — fine tra %4</translation>
    </message>
    <message>
        <source>Done: %1 measured</source>
        <translation>Finito: %1 misurati</translation>
    </message>
    <message>
        <source>Stopped: %1</source>
        <translation>Fermato: %1</translation>
    </message>
    <message>
        <source>%1 line (slope %2)</source>
        <translation>retta %1 (pendenza %2)</translation>
    </message>
    <message>
        <source>Collecting data: the first curve points come after a few seconds of measurement</source>
        <translation>Raccolta dati: i primi punti della curva arrivano dopo qualche secondo di misura</translation>
    </message>
    <message>
        <source>no points</source>
        <translation>nessun punto</translation>
    </message>
    <message>
        <source>Channel</source>
        <translation>Canale</translation>
    </message>
    <message>
        <source>%1 interval</source>
        <translation>intervallo di %1</translation>
    </message>
    <message>
        <source>n/d</source>
        <translation>n/d</translation>
    </message>
    <message>
        <source>no fit yet</source>
        <translation>ancora nessun fit</translation>
    </message>
    <message>
        <source>No temperatures yet</source>
        <translation>Ancora nessuna temperatura</translation>
    </message>
    <message>
        <source>&lt;b&gt;Warming up&lt;/b&gt; — settled when every board drifts less than %1 °C/min</source>
        <translation>&lt;b&gt;Riscaldamento&lt;/b&gt; — stabile quando ogni scheda deriva meno di %1 °C/min</translation>
    </message>
    <message>
        <source>&lt;b&gt;Settled&lt;/b&gt; after %1; stability band ±%2 °C</source>
        <translation>&lt;b&gt;Stabile&lt;/b&gt; dopo %1; banda di stabilità ±%2 °C</translation>
    </message>
    <message>
        <source>No temperature warnings</source>
        <translation>Nessun avviso di temperatura</translation>
    </message>
    <message>
        <source>%1 (read-out)</source>
        <translation>%1 (lettura)</translation>
    </message>
    <message>
        <source>&lt;b&gt;Warm-up skipped&lt;/b&gt;; stability band ±%1 °C around the first measured second</source>
        <translation>&lt;b&gt;Riscaldamento saltato&lt;/b&gt;; banda di stabilità ±%1 °C attorno al primo secondo misurato</translation>
    </message>
    <message>
        <source>&lt;b&gt;Not settled&lt;/b&gt;: %1</source>
        <translation>&lt;b&gt;Non stabile&lt;/b&gt;: %1</translation>
    </message>
    <message>
        <source>No temperatures: the band cannot be checked</source>
        <translation>Nessuna temperatura: la banda non può essere verificata</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::ChartsCurvePlot</name>
    <message>
        <source>Drag a marker to move its fit region; drag elsewhere to zoom; wheel: zoom; double click: fit; right click: export</source>
        <translation>Trascina un marcatore per spostarne la regione di fit; trascina altrove per ingrandire; rotella: zoom; doppio clic: adatta; clic destro: esporta</translation>
    </message>
    <message>
        <source> (interval)</source>
        <translation> (intervallo)</translation>
    </message>
    <message>
        <source>markers</source>
        <translation>marcatori</translation>
    </message>
    <message>
        <source>Export as PNG or SVG…</source>
        <translation>Esporta come PNG o SVG…</translation>
    </message>
    <message>
        <source>Fit to data</source>
        <translation>Adatta ai dati</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::Compass</name>
    <message>
        <source>ESKF %1   reference %2</source>
        <translation>ESKF %1   riferimento %2</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::CurvePlot</name>
    <message>
        <source>Export plot</source>
        <translation>Esporta grafico</translation>
    </message>
    <message>
        <source>PNG image (*.png);;SVG drawing (*.svg)</source>
        <translation>Immagine PNG (*.png);;Disegno SVG (*.svg)</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::LiveView</name>
    <message>
        <source>Angular rate</source>
        <translation>Velocità angolare</translation>
    </message>
    <message>
        <source>Specific force</source>
        <translation>Forza specifica</translation>
    </message>
    <message>
        <source>Magnetic field</source>
        <translation>Campo magnetico</translation>
    </message>
    <message>
        <source>Temperature</source>
        <translation>Temperatura</translation>
    </message>
    <message>
        <source>AHRS attitude</source>
        <translation>Assetto AHRS</translation>
    </message>
    <message>
        <source>Sources</source>
        <translation>Sorgenti</translation>
    </message>
    <message>
        <source>Sensors</source>
        <translation>Sensori</translation>
    </message>
    <message>
        <source>Axes</source>
        <translation>Assi</translation>
    </message>
    <message>
        <source>Window</source>
        <translation>Finestra</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>%1 min</source>
        <translation>%1 min</translation>
    </message>
    <message>
        <source>1 h</source>
        <translation>1 h</translation>
    </message>
    <message>
        <source>Time window on the device clock ([ shorter, ] longer)</source>
        <translation>Finestra temporale sull&apos;orologio del dispositivo ([ più corta, ] più lunga)</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pausa</translation>
    </message>
    <message>
        <source>Freeze the plots (Space); the recorder keeps going</source>
        <translation>Blocca i grafici (Spazio); la registrazione continua</translation>
    </message>
    <message>
        <source>Autoscale</source>
        <translation>Scala automatica</translation>
    </message>
    <message>
        <source>Fit the value axes to the data (A)</source>
        <translation>Adatta gli assi dei valori ai dati (A)</translation>
    </message>
    <message>
        <source>Follow live</source>
        <translation>Segui dal vivo</translation>
    </message>
    <message>
        <source>Back to the newest window with autoscale (Home, double click)</source>
        <translation>Torna alla finestra più recente con scala automatica (Home, doppio clic)</translation>
    </message>
    <message>
        <source>waiting for data</source>
        <translation>in attesa di dati</translation>
    </message>
    <message>
        <source>Wheel: zoom time; Ctrl+wheel: zoom values; drag: pan; Shift+drag: zoom to area; double click: follow live; right click: export</source>
        <translation>Rotella: zoom del tempo; Ctrl+rotella: zoom dei valori; trascina: sposta; Maiusc+trascina: zoom sull&apos;area; doppio clic: segui dal vivo; clic destro: esporta</translation>
    </message>
    <message>
        <source>&amp;Autoscale</source>
        <translation>Scala &amp;automatica</translation>
    </message>
    <message>
        <source>&amp;Follow live</source>
        <translation>&amp;Segui dal vivo</translation>
    </message>
    <message>
        <source>Zoom &amp;in (time)</source>
        <translation>&amp;Ingrandisci (tempo)</translation>
    </message>
    <message>
        <source>Zoom &amp;out (time)</source>
        <translation>&amp;Riduci (tempo)</translation>
    </message>
    <message>
        <source>Pan &amp;left</source>
        <translation>Sposta a si&amp;nistra</translation>
    </message>
    <message>
        <source>Pan &amp;right</source>
        <translation>Sposta a &amp;destra</translation>
    </message>
    <message>
        <source>&amp;Shorter window</source>
        <translation>Finestra più &amp;corta</translation>
    </message>
    <message>
        <source>&amp;Longer window</source>
        <translation>Finestra più &amp;lunga</translation>
    </message>
    <message>
        <source>&amp;Export plot…</source>
        <translation>&amp;Esporta grafico…</translation>
    </message>
    <message>
        <source>No plot named &quot;%1&quot;</source>
        <translation>Nessun grafico di nome &quot;%1&quot;</translation>
    </message>
    <message>
        <source>no channel selected</source>
        <translation>nessun canale selezionato</translation>
    </message>
    <message>
        <source>no samples in this window</source>
        <translation>nessun campione in questa finestra</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::MagCalView</name>
    <message>
        <source>Source</source>
        <translation>Sorgente</translation>
    </message>
    <message>
        <source>Points</source>
        <translation>Punti</translation>
    </message>
    <message>
        <source>Coverage [%]</source>
        <translation>Copertura [%]</translation>
    </message>
    <message>
        <source>Fit error [%]</source>
        <translation>Errore di fit [%]</translation>
    </message>
    <message>
        <source>Verdict</source>
        <translation>Esito</translation>
    </message>
    <message>
        <source>Rotate the cube slowly through every orientation: the map fills as the field directions are seen.</source>
        <translation>Ruota lentamente il cubo in ogni orientamento: la mappa si riempie man mano che le direzioni del campo vengono viste.</translation>
    </message>
    <message>
        <source>&amp;Fit now</source>
        <translation>&amp;Fit ora</translation>
    </message>
    <message>
        <source>C&amp;lear</source>
        <translation>&amp;Azzera</translation>
    </message>
    <message>
        <source>&amp;Save CAL.json…</source>
        <translation>&amp;Salva CAL.json…</translation>
    </message>
    <message>
        <source>pass</source>
        <translation>superato</translation>
    </message>
    <message>
        <source>fail</source>
        <translation>non superato</translation>
    </message>
    <message>
        <source>no fit</source>
        <translation>nessun fit</translation>
    </message>
    <message>
        <source>No magnetometer data yet: connect a device.</source>
        <translation>Ancora nessun dato del magnetometro: collega un dispositivo.</translation>
    </message>
    <message>
        <source>AHRS axes</source>
        <translation>assi dell&apos;AHRS</translation>
    </message>
    <message>
        <source>body axes (board R_bm)</source>
        <translation>assi del corpo (R_bm della scheda)</translation>
    </message>
    <message>
        <source>%1 points, coverage %2 % (live).</source>
        <translation>%1 punti, copertura %2 % (dal vivo).</translation>
    </message>
    <message>
        <source>%1: no fit yet. Rotate the cube through every orientation, then press Fit now.</source>
        <translation>%1: ancora nessun fit. Ruota il cubo in ogni orientamento, poi premi Fit ora.</translation>
    </message>
    <message>
        <source>Hard iron [µT]: %1, %2, %3</source>
        <translation>Ferro duro [µT]: %1, %2, %3</translation>
    </message>
    <message>
        <source>Soft iron:</source>
        <translation>Ferro dolce:</translation>
    </message>
    <message>
        <source>Field: %1 µT (%2–%3)</source>
        <translation>Campo: %1 µT (%2–%3)</translation>
    </message>
    <message>
        <source>Fit error: %1 % (≤ %2 %)</source>
        <translation>Errore di fit: %1 % (≤ %2 %)</translation>
    </message>
    <message>
        <source>Coverage: %1 % (≥ %2 %)</source>
        <translation>Copertura: %1 % (≥ %2 %)</translation>
    </message>
    <message>
        <source>Largest gap: %1° (≤ %2°)</source>
        <translation>Lacuna massima: %1° (≤ %2°)</translation>
    </message>
    <message>
        <source>Samples: %1 (≥ %2)</source>
        <translation>Campioni: %1 (≥ %2)</translation>
    </message>
    <message>
        <source>Verdict: pass</source>
        <translation>Esito: superato</translation>
    </message>
    <message>
        <source>Verdict: fail — %1</source>
        <translation>Esito: non superato — %1</translation>
    </message>
    <message>
        <source>%1: calibration passes; save it as CAL.json for rimu attitude --mag-cal.</source>
        <translation>%1: la calibrazione è superata; salvala come CAL.json per rimu attitude --mag-cal.</translation>
    </message>
    <message>
        <source>%1: %2 — keep rotating, especially towards the empty cells.</source>
        <translation>%1: %2 — continua a ruotare, soprattutto verso le celle vuote.</translation>
    </message>
    <message>
        <source>Cannot save %1: %2</source>
        <translation>Impossibile salvare %1: %2</translation>
    </message>
    <message>
        <source>no fit for this magnetometer yet</source>
        <translation>ancora nessun fit per questo magnetometro</translation>
    </message>
    <message>
        <source>Save magnetometer calibration</source>
        <translation>Salva la calibrazione del magnetometro</translation>
    </message>
    <message>
        <source>JSON files (*.json)</source>
        <translation>File JSON (*.json)</translation>
    </message>
    <message>
        <source>Saved %1 (rimu attitude --source %2 --mag-cal %1).</source>
        <translation>Salvato %1 (rimu attitude --source %2 --mag-cal %1).</translation>
    </message>
    <message>
        <source>%1: %2 — the field has not turned yet: rotate the cube through many orientations.</source>
        <translation>%1: %2 — il campo non è ancora cambiato: ruota il cubo in molti orientamenti.</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::MagSphereWidget</name>
    <message>
        <source>No magnetometer data</source>
        <translation>Nessun dato del magnetometro</translation>
    </message>
    <message>
        <source>Coverage map (azimuth across, z from +1 at the top to -1): %1 % of the cells</source>
        <translation>Mappa di copertura (azimut in orizzontale, z da +1 in alto a -1): %1 % delle celle</translation>
    </message>
    <message>
        <source>%1 [µT]</source>
        <translation>%1 [µT]</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::PainterPlot</name>
    <message>
        <source>t = %1 s</source>
        <translation>t = %1 s</translation>
    </message>
    <message>
        <source>time to the newest sample [%1]</source>
        <translation>tempo rispetto al campione più recente [%1]</translation>
    </message>
    <message>
        <source>device time [%1]</source>
        <translation>tempo del dispositivo [%1]</translation>
    </message>
    <message>
        <source>t = %1 s (device %2 s)</source>
        <translation>t = %1 s (dispositivo %2 s)</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::PlotView</name>
    <message>
        <source>Export plot</source>
        <translation>Esporta grafico</translation>
    </message>
    <message>
        <source>PNG image (*.png);;SVG drawing (*.svg)</source>
        <translation>Immagine PNG (*.png);;Disegno SVG (*.svg)</translation>
    </message>
    <message>
        <source>Export as PNG or SVG…</source>
        <translation>Esporta come PNG o SVG…</translation>
    </message>
    <message>
        <source>Reset view</source>
        <translation>Ripristina la vista</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::PsdView</name>
    <message>
        <source>Channel</source>
        <translation>Canale</translation>
    </message>
    <message>
        <source>Segment</source>
        <translation>Segmento</translation>
    </message>
    <message>
        <source>Refresh</source>
        <translation>Aggiorna</translation>
    </message>
    <message>
        <source>frequency [Hz]</source>
        <translation>frequenza [Hz]</translation>
    </message>
    <message>
        <source>amplitude spectral density</source>
        <translation>densità spettrale di ampiezza</translation>
    </message>
    <message>
        <source>Power spectral density (Welch, Hann, 50 % overlap)</source>
        <translation>Densità spettrale di potenza (Welch, Hann, sovrapposizione 50 %)</translation>
    </message>
    <message>
        <source>No data</source>
        <translation>Nessun dato</translation>
    </message>
    <message>
        <source>No samples yet: connect a device</source>
        <translation>Ancora nessun campione: connetti un dispositivo</translation>
    </message>
    <message>
        <source>ASD [%1/√Hz]</source>
        <translation>ASD [%1/√Hz]</translation>
    </message>
    <message>
        <source>%1 samples at %2 Hz, %3 segments, resolution %4 Hz</source>
        <translation>%1 campioni a %2 Hz, %3 segmenti, risoluzione %4 Hz</translation>
    </message>
    <message>
        <source>Reset zoom</source>
        <translation>Ripristina zoom</translation>
    </message>
    <message>
        <source>Fit the plot to the spectrum again (or double click the plot)</source>
        <translation>Adatta di nuovo il grafico allo spettro (o doppio clic sul grafico)</translation>
    </message>
</context>
<context>
    <name>rimu::widgets::WeightsView</name>
    <message>
        <source>Method</source>
        <translation>Metodo</translation>
    </message>
    <message>
        <source>Undo</source>
        <translation>Annulla</translation>
    </message>
    <message>
        <source>Redo</source>
        <translation>Ripeti</translation>
    </message>
    <message>
        <source>Normalise</source>
        <translation>Normalizza</translation>
    </message>
    <message>
        <source>Scale every axis so that its weights sum to 1</source>
        <translation>Scala ogni asse perché i suoi pesi sommino a 1</translation>
    </message>
    <message>
        <source>Compare with file…</source>
        <translation>Confronta con un file…</translation>
    </message>
    <message>
        <source>Save / export…</source>
        <translation>Salva / esporta…</translation>
    </message>
    <message>
        <source>Upload to device</source>
        <translation>Carica sul dispositivo</translation>
    </message>
    <message>
        <source>Send the weights as a blob, read them back and compare</source>
        <translation>Invia i pesi come blob, rileggili e confronta</translation>
    </message>
    <message>
        <source>Weights per board and body axis (edit a cell; each axis must sum to 1)</source>
        <translation>Pesi per scheda e asse del corpo (modifica una cella; ogni asse deve sommare a 1)</translation>
    </message>
    <message>
        <source>Predicted noise of the fused IMU (white noise N per body axis)</source>
        <translation>Rumore previsto dell&apos;IMU fusa (rumore bianco N per asse del corpo)</translation>
    </message>
    <message>
        <source>Note</source>
        <translation>Nota</translation>
    </message>
    <message>
        <source>Edited table</source>
        <translation>Tabella modificata</translation>
    </message>
    <message>
        <source>No table to compare with</source>
        <translation>Nessuna tabella con cui confrontare</translation>
    </message>
    <message>
        <source>%1 refused: %2</source>
        <translation>%1 rifiutato: %2</translation>
    </message>
    <message>
        <source>Set b%1 %2 %3 to %4</source>
        <translation>Imposta b%1 %2 %3 a %4</translation>
    </message>
    <message>
        <source>no weight table yet</source>
        <translation>ancora nessuna tabella dei pesi</translation>
    </message>
    <message>
        <source>sum</source>
        <translation>somma</translation>
    </message>
    <message>
        <source>No weights yet: run a characterization and press &quot;Compute weights&quot;, or compare with a file.</source>
        <translation>Ancora nessun peso: esegui una caratterizzazione e premi &quot;Calcola i pesi&quot;, o confronta con un file.</translation>
    </message>
    <message>
        <source>, edited</source>
        <translation>, modificata</translation>
    </message>
    <message>
        <source>Not valid: %1</source>
        <translation>Non valida: %1</translation>
    </message>
    <message>
        <source>no noise parameters</source>
        <translation>nessun parametro di rumore</translation>
    </message>
    <message>
        <source>with your edits</source>
        <translation>con le tue modifiche</translation>
    </message>
    <message>
        <source>Cannot read %1: %2</source>
        <translation>Impossibile leggere %1: %2</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>%1 has %2 boards, this table %3: no cell-by-cell difference</source>
        <translation>%1 ha %2 schede, questa tabella %3: nessuna differenza cella per cella</translation>
    </message>
    <message>
        <source>Difference against %1 (this − that): largest %2</source>
        <translation>Differenza rispetto a %1 (questa − quella): massima %2</translation>
    </message>
    <message>
        <source>the reference</source>
        <translation>il riferimento</translation>
    </message>
    <message>
        <source>Cannot save %1: %2</source>
        <translation>Impossibile salvare %1: %2</translation>
    </message>
    <message>
        <source>Save weights</source>
        <translation>Salva i pesi</translation>
    </message>
    <message>
        <source>Compare with weight file</source>
        <translation>Confronta con un file di pesi</translation>
    </message>
    <message>
        <source>Weight files (*.json *.h *.bin);;All files (*)</source>
        <translation>File di pesi (*.json *.h *.bin);;Tutti i file (*)</translation>
    </message>
    <message>
        <source>Compare</source>
        <translation>Confronta</translation>
    </message>
    <message>
        <source>Uploading %1 bytes…</source>
        <translation>Caricamento di %1 byte…</translation>
    </message>
    <message>
        <source>Uploaded and verified: %1</source>
        <translation>Caricati e verificati: %1</translation>
    </message>
    <message>
        <source>Upload failed: %1</source>
        <translation>Caricamento non riuscito: %1</translation>
    </message>
    <message>
        <source>Write the table in the chosen format (Ctrl+S)</source>
        <translation>Scrive la tabella nel formato scelto (Ctrl+S)</translation>
    </message>
    <message>
        <source>Compare with device</source>
        <translation>Confronta con il dispositivo</translation>
    </message>
    <message>
        <source>Read the table the connected device holds (READ_WEIGHTS) and show the difference per cell</source>
        <translation>Leggi la tabella contenuta nel dispositivo collegato (READ_WEIGHTS) e mostra la differenza per cella</translation>
    </message>
    <message>
        <source>Reading the device&apos;s weights…</source>
        <translation>Lettura dei pesi del dispositivo…</translation>
    </message>
    <message>
        <source>Compare with catalog…</source>
        <translation>Confronta con il catalogo…</translation>
    </message>
    <message>
        <source>Choose a batch&apos;s newest weight table in the catalog and show the difference per cell</source>
        <translation>Scegli la tabella dei pesi più recente di un lotto nel catalogo e mostra la differenza per cella</translation>
    </message>
    <message>
        <source>Open…</source>
        <translation>Apri…</translation>
    </message>
    <message>
        <source>Open a weight file (json, C header or blob) as the table, to inspect, edit, export or upload it</source>
        <translation>Apri un file di pesi (json, header C o blob) come tabella, per esaminarlo, modificarlo, esportarlo o caricarlo</translation>
    </message>
    <message>
        <source>Opened %1: %2 boards.</source>
        <translation>Aperto %1: %2 schede.</translation>
    </message>
    <message>
        <source>Open weight file</source>
        <translation>Apri un file di pesi</translation>
    </message>
    <message>
        <source>Open weights</source>
        <translation>Apri i pesi</translation>
    </message>
    <message>
        <source>Exclude board</source>
        <translation>Escludi scheda</translation>
    </message>
    <message>
        <source>Leave the board of the selected row out of the fusion: weight 0 for every sensor and axis, the other boards renormalised</source>
        <translation>Esclude dalla fusione la scheda della riga selezionata: peso 0 per ogni sensore e asse, le altre schede rinormalizzate</translation>
    </message>
    <message>
        <source>Cannot exclude: %1</source>
        <translation>Impossibile escludere: %1</translation>
    </message>
    <message>
        <source>select a board&apos;s row first</source>
        <translation>seleziona prima la riga di una scheda</translation>
    </message>
    <message>
        <source>%1 is excluded already</source>
        <translation>%1 è già esclusa</translation>
    </message>
    <message>
        <source>Exclude %1</source>
        <translation>Escludi %1</translation>
    </message>
    <message>
        <source>%1 (excluded)</source>
        <translation>%1 (esclusa)</translation>
    </message>
    <message>
        <source>Valid: %1 boards, method %2%3%4</source>
        <translation>Valida: %1 schede, metodo %2%3%4</translation>
    </message>
    <message>
        <source>, excluded: %1</source>
        <translation>, escluse: %1</translation>
    </message>
</context>
</TS>
