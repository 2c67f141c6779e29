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
</context>
<context>
    <name>rimu::station::HealthPanel</name>
    <message>
        <source>Rate [Hz]</source>
        <translation>Frequenza [Hz]</translation>
    </message>
    <message>
        <source>Samples</source>
        <translation>Campioni</translation>
    </message>
    <message>
        <source>Errors</source>
        <translation>Errori</translation>
    </message>
    <message>
        <source>Temp [degC]</source>
        <translation>Temp [°C]</translation>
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
        <translation>ok</translation>
    </message>
    <message>
        <source>frames %1 · CRC errors %2 · gaps %3 (lost %4) · skipped bytes %5 · malformed %6&lt;br&gt;STIM300 %7 · AHRS %8 · device time %9 s</source>
        <translation>frame %1 · errori CRC %2 · buchi %3 (persi %4) · byte saltati %5 · malformati %6&lt;br&gt;STIM300 %7 · AHRS %8 · tempo dispositivo %9 s</translation>
    </message>
    <message>
        <source>&lt;br&gt;first problem: %1</source>
        <translation>&lt;br&gt;primo problema: %1</translation>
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
    <name>rimu::widgets::PainterPlot</name>
    <message>
        <source>t = %1 s</source>
        <translation>t = %1 s</translation>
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
        <source>Valid: %1 boards, method %2%3</source>
        <translation>Valida: %1 schede, metodo %2%3</translation>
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
</context>
</TS>
