<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="ru_RU" sourcelanguage="en">
<context>
    <name>CalibrateAlgorithm</name>
    <message>
        <location filename="../algorithms/calibrate.py" line="45"/>
        <source>Calibrate camera from reference photos</source>
        <translation>Калибровка камеры по эталонным снимкам</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="46"/>
        <source>Calibration</source>
        <translation>Калибровка</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="49"/>
        <source>Learns what the metadata of a camera gets wrong from a few reference photos whose ground footprint (a polygon of the photo's 4 image corners) or ground control points (points with photo, col, row and optionally z) you know, and writes a calibration file for footprints, pixels to ground and the other algorithms. The rigorous method (default) fits boresight, focal scale, principal point, lens k1 and a camera position offset by robust least squares, after trying the 24 axis-aligned camera mountings and both yaw sources, and, when the references show them clearly, a level tilt of all cameras, the part of the aircraft's lean the gimbal follows and the delay between the position fix and the exposure; parameters the references cannot determine stay fixed and are reported, and a reference photo far out from the others is left out of the fit, with a warning. The paper method reproduces Richter &amp; Chuklin (2024): a search over angle 'views' and the calibrated basis of formulas (5)–(9). The optional HTML report has every parameter with its uncertainty, the residuals per photo in metres and pixels, leave-one-out errors and a picture of them.</source>
        <translation>Определяет, в чём ошибаются метаданные камеры, по нескольким эталонным снимкам с известным контуром на местности (полигон из 4 углов кадра) или известными опорными точками (точки с полями photo, col, row и, при наличии, z), и записывает файл калибровки для контуров снимков, пересчёта пикселей в координаты местности и остальных алгоритмов. Строгий метод (по умолчанию) уточняет робастным методом наименьших квадратов углы рассогласования осей (boresight), масштаб фокусного расстояния, главную точку, коэффициент дисторсии объектива k1 и смещение положения камеры, перебрав 24 варианта установки камеры вдоль осей и оба источника угла рыскания, а если эталоны это ясно показывают, — также общий наклон всех камер, долю крена и тангажа аппарата, которую повторяет подвес, и задержку между определением координат и экспонированием; параметры, которые эталоны не определяют, остаются фиксированными и указываются в отчёте, а эталонный снимок, резко выбивающийся из остальных, исключается из уравнивания с предупреждением. Метод статьи воспроизводит Рихтер и Чуклин (2024): перебор «видов» углов и калиброванный базис по формулам (5)–(9). Необязательный HTML-отчёт содержит все параметры с их погрешностями, невязки по каждому снимку в метрах и пикселях, ошибки скользящего контроля (leave-one-out) и их схему.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="66"/>
        <source>Photos folder</source>
        <translation>Папка снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="66"/>
        <source>The folder holding the reference photos (more photos may be there).</source>
        <translation>Папка с эталонными снимками (в ней могут быть и другие снимки).</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="70"/>
        <source>Reference footprints or control points</source>
        <translation>Эталонные полигоны или опорные точки</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="70"/>
        <source>Polygons: one per reference photo, its 4 vertices the ground positions of the photo&apos;s corners. Points: ground control points with fields col, row (the pixel in the photo) and optionally z. Any CRS; the photo named in PHOTO_FIELD.</source>
        <translation>Полигоны: по одному на эталонный снимок, 4 вершины — положения углов кадра на местности. Точки: опорные точки с полями col, row (пиксель на снимке) и, при наличии, z. Любая система координат; снимок указывается в поле PHOTO_FIELD.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="78"/>
        <source>Photo name field</source>
        <translation>Поле имени снимка</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="78"/>
        <source>Field with the photo&apos;s file name (case-insensitive, with or without extension), in the reference layer and the control points.</source>
        <translation>Поле с именем файла снимка (без учёта регистра, с расширением или без) в эталонном слое и в слое опорных точек.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="83"/>
        <source>More ground control points</source>
        <translation>Дополнительные опорные точки</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="83"/>
        <source>Rigorous method: ground control points (photo, col, row, optional z) used together with the reference footprints.</source>
        <translation>Строгий метод: опорные точки (photo, col, row, необязательное z), используемые вместе с эталонными полигонами.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="88"/>
        <source>Corner order of the polygons</source>
        <translation>Порядок углов полигонов</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="88"/>
        <source>Automatic (any start vertex, winding)</source>
        <translation>Автоматически (любая начальная вершина и направление обхода)</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="88"/>
        <source>TL, BL, BR, TR (the paper&apos;s)</source>
        <translation>ВЛ, НЛ, НП, ВП (как в статье)</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="88"/>
        <source>TL, TR, BR, BL</source>
        <translation>ВЛ, ВП, НП, НЛ</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="88"/>
        <source>How a polygon&apos;s vertices map to the image corners: found automatically per polygon (the order that fits, any start vertex, either winding; the order its corner_order field records, as the photo dock draws them), or given as image corners: top-left TL, bottom-left BL, bottom-right BR, top-right TR.</source>
        <translation>Как вершины полигона соответствуют углам кадра: определяется автоматически для каждого полигона (подходящий порядок, любая начальная вершина и любое направление обхода; либо порядок из поля corner_order, которое записывает панель снимка при оцифровке) или задаётся углами кадра: верхний левый ВЛ (TL), нижний левый НЛ (BL), нижний правый НП (BR), верхний правый ВП (TR).</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="97"/>
        <source>Method</source>
        <translation>Метод</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="97"/>
        <source>Rigorous (pinhole + lens, least squares)</source>
        <translation>Строгий (центральная проекция + объектив, МНК)</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="97"/>
        <source>Paper (Richter &amp; Chuklin 2024)</source>
        <translation>По статье (Рихтер и Чуклин, 2024)</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="97"/>
        <source>Rigorous (a real camera model; the default) or the paper&apos;s method.</source>
        <translation>Строгий (настоящая модель камеры; по умолчанию) или метод статьи.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="102"/>
        <source>DEM</source>
        <translation>ЦМР</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="102"/>
        <source>Ground heights of the reference points (any CRS). Without it: a point&apos;s z field or Z, else the photo&apos;s metadata ground plane.</source>
        <translation>Высоты местности в эталонных точках (любая система координат). Без неё: поле z точки или её Z, иначе плоскость земли по метаданным снимка.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="105"/>
        <source>Calibration file</source>
        <translation>Файл калибровки</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="105"/>
        <source>Where to write the calibration (JSON, written atomically).</source>
        <translation>Куда записать калибровку (JSON, запись атомарная).</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="108"/>
        <source>Report</source>
        <translation>Отчёт</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="108"/>
        <source>Optional HTML report: parameters ± σ, residuals, leave-one-out, picture.</source>
        <translation>Необязательный HTML-отчёт: параметры ± σ, невязки, скользящий контроль, схема.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="112"/>
        <source>Paper method: force a view</source>
        <translation>Метод статьи: задать вид</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="112"/>
        <source>Paper method only: use this view instead of the best by formula (4), written as d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2) (the paper's Table 6 view 4). It must survive the view search on the references.</source>
        <translation>Только для метода статьи: использовать этот вид вместо лучшего по формуле (4), в записи d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2) (вид 4 из таблицы 6 статьи). Вид должен пройти отбор видов на эталонах.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="118"/>
        <source>Include sub-folders</source>
        <translation>Включая подпапки</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="118"/>
        <source>Also look for the reference photos in sub-folders.</source>
        <translation>Искать эталонные снимки и в подпапках.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="122"/>
        <source>RMS residual (m)</source>
        <translation>СКО невязок (м)</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="123"/>
        <source>Reference photos used</source>
        <translation>Использовано эталонных снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="142"/>
        <source>The paper method calibrates from footprint polygons, not control points.</source>
        <translation>Метод статьи калибрует по полигонам контуров снимков, а не по опорным точкам.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="147"/>
        <source>{0} has the same name as {1}; using the latter</source>
        <translation>{0} называется так же, как {1}; используется второй</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="149"/>
        <source>reference</source>
        <translation>эталон</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="149"/>
        <source>control point</source>
        <translation>опорная точка</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="152"/>
        <source>Cancelled.</source>
        <translation>Отменено.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="155"/>
        <source>{0} reference photo(s) cannot be read (see the log).</source>
        <translation>Не удаётся прочитать эталонные снимки: {0} (см. журнал).</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="185"/>
        <source>Cancelled: no calibration written.</source>
        <translation>Отменено: калибровка не записана.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="194"/>
        <source>Calibration written to {0}: RMS residual {1:.3f} m on {2} reference photos{3}</source>
        <translation>Калибровка записана в {0}: СКО невязок {1:.3f} м по эталонным снимкам ({2}){3}</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="194"/>
        <source>; report: {0}</source>
        <translation>; отчёт: {0}</translation>
    </message>
</context>
<context>
    <name>CalibrationChooser</name>
    <message>
        <location filename="../gui/calibration_chooser.py" line="27"/>
        <source>none: the metadata as they are</source>
        <translation>нет: метаданные как есть</translation>
    </message>
    <message>
        <location filename="../gui/calibration_chooser.py" line="30"/>
        <source>Choose a calibration file (remembered in the project)</source>
        <translation>Выбрать файл калибровки (запоминается в проекте)</translation>
    </message>
    <message>
        <location filename="../gui/calibration_chooser.py" line="34"/>
        <source>No calibration</source>
        <translation>Без калибровки</translation>
    </message>
    <message>
        <location filename="../gui/calibration_chooser.py" line="52"/>
        <source>Calibration file</source>
        <translation>Файл калибровки</translation>
    </message>
    <message>
        <location filename="../gui/calibration_chooser.py" line="52"/>
        <source>DirectGeo calibration (*.json);;All files (*)</source>
        <translation>Калибровка DirectGeo (*.json);;Все файлы (*)</translation>
    </message>
</context>
<context>
    <name>ControlPanel</name>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>ID</source>
        <translation>ID</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>Name</source>
        <translation>Имя</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>Photo</source>
        <translation>Снимок</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>col</source>
        <translation>столбец</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>row</source>
        <translation>строка</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>X</source>
        <translation>X</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>Y</source>
        <translation>Y</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>Z</source>
        <translation>Z</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>res m</source>
        <translation>невязка, м</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>res px</source>
        <translation>невязка, пкс</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="28"/>
        <source>LOO m</source>
        <translation>LOO, м</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="59"/>
        <source>The control-point layer (fields photo, col, row, z)</source>
        <translation>Слой опорных точек (поля photo, col, row, z)</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="61"/>
        <source>New layer</source>
        <translation>Новый слой</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="61"/>
        <source>a new control-point GeoPackage beside the photos</source>
        <translation>новый GeoPackage опорных точек рядом со снимками</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="64"/>
        <source>Pick control points</source>
        <translation>Указать опорные точки</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="64"/>
        <source>click a pixel in the photo, then the same place on the map (or the other way round); Shift+click moves the selected point; Esc cancels</source>
        <translation>щёлкните пиксель на снимке, затем то же место на карте (или наоборот); Shift+щелчок перемещает выбранную точку; Esc — отмена</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="70"/>
        <source>Delete</source>
        <translation>Удалить</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="70"/>
        <source>delete the selected control point (Delete)</source>
        <translation>удалить выбранную опорную точку (Delete)</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="73"/>
        <source>Calibrate</source>
        <translation>Калибровать</translation>
    </message>
    <message>
        <location filename="../gui/control_panel.py" line="73"/>
        <source>calibrate the camera from these points</source>
        <translation>откалибровать камеру по этим точкам</translation>
    </message>
</context>
<context>
    <name>CoverageAlgorithm</name>
    <message>
        <location filename="../algorithms/coverage.py" line="28"/>
        <source>Footprint contains the polygon</source>
        <translation>Контур снимка содержит полигон</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="28"/>
        <source>Footprint overlaps the polygon</source>
        <translation>Контур снимка пересекает полигон</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="32"/>
        <source>Photos covering features</source>
        <translation>Снимки, покрывающие объекты</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="33"/>
        <source>Mapping</source>
        <translation>Проецирование на местность</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="36"/>
        <source>How many and which photos cover each feature. A point is covered by a photo that sees it (on the image, in front of the camera, with a DEM not hidden behind terrain; height from a &apos;z&apos; field, the geometry&apos;s Z, the DEM or the metadata ground plane). A polygon is covered by a photo whose ground footprint contains it, or overlaps it (MODE).</source>
        <translation>Сколько и какие снимки покрывают каждый объект. Точку покрывает снимок, который её видит (в пределах кадра, перед камерой, а при наличии ЦМР — не заслонённой рельефом; высота из поля «z», Z геометрии, ЦМР или плоскости земли по метаданным). Полигон покрывает снимок, контур которого на местности содержит его или пересекается с ним (MODE).</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="45"/>
        <source>Points or polygons</source>
        <translation>Точки или полигоны</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="45"/>
        <source>Features in any CRS.</source>
        <translation>Объекты в любой системе координат.</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="51"/>
        <source>Polygons</source>
        <translation>Полигоны</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="51"/>
        <source>For polygons: count the photos whose footprint contains the whole polygon, or those whose footprint overlaps it.</source>
        <translation>Для полигонов: считать снимки, контур которых содержит весь полигон, или те, контур которых пересекается с ним.</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="56"/>
        <source>Coverage</source>
        <translation>Покрытие</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="56"/>
        <source>The input with photo_count and photos (comma-separated names).</source>
        <translation>Входной слой с полями photo_count и photos (имена через запятую).</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="65"/>
        <source>The layer has no CRS.</source>
        <translation>У слоя не задана система координат.</translation>
    </message>
    <message>
        <location filename="../algorithms/coverage.py" line="81"/>
        <source>Cancelled.</source>
        <translation>Отменено.</translation>
    </message>
</context>
<context>
    <name>DirectGeo</name>
    <message>
        <location filename="../algorithms/provider.py" line="31"/>
        <source>DirectGeo — drone photos to ground coordinates</source>
        <translation>DirectGeo — от снимков с БПЛА к координатам местности</translation>
    </message>
</context>
<context>
    <name>DirectGeoAlgorithm</name>
    <message>
        <location filename="../algorithms/base.py" line="209"/>
        <source>Parameters</source>
        <translation>Параметры</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="229"/>
        <source>Photo name or pattern</source>
        <translation>Имя снимка или шаблон</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="250"/>
        <source>No photo folder given.</source>
        <translation>Не указана папка снимков.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="295"/>
        <source>Skipped {0}: {1}</source>
        <translation>Пропущен {0}: {1}</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="258"/>
        <source>No JPEG photos (.jpg, .jpeg) in {0}{1}.</source>
        <translation>Нет снимков JPEG (.jpg, .jpeg) в {0}{1}.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="264"/>
        <source> (sub-folders not searched)</source>
        <translation> (подпапки не просматривались)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="264"/>
        <source>No photo named like &apos;{0}&apos; (PHOTO_PATTERN) in {1}{2}.</source>
        <translation>Нет снимка с именем вида «{0}» (PHOTO_PATTERN) в {1}{2}.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="268"/>
        <source>{0} photos match &apos;{1}&apos;</source>
        <translation>Снимков, подходящих под «{1}»: {0}</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="287"/>
        <source>Cancelled.</source>
        <translation>Отменено.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="358"/>
        <source>Cancelled; the partial output was removed.</source>
        <translation>Отменено; частично записанный результат удалён.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="229"/>
        <source>Use only the photos whose file name matches: one name (with or without extension, e.g. DJI_0012) or a pattern with * and ? (e.g. *_0012* or DJI_00[1-3]*.JPG), case-insensitive. Empty: every photo of the folder.</source>
        <translation>Использовать только снимки, имя файла которых подходит: одно имя (с расширением или без, например DJI_0012) или шаблон с * и ? (например *_0012* или DJI_00[1-3]*.JPG), без учёта регистра. Пусто — все снимки папки.</translation>
    </message>
</context>
<context>
    <name>DirectGeoPlugin</name>
    <message>
        <location filename="../plugin.py" line="77"/>
        <source>DirectGeo</source>
        <translation>DirectGeo</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="79"/>
        <source>DirectGeo photo</source>
        <translation>DirectGeo: снимок</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="79"/>
        <source>Show a photo beside the map: click it to see and measure on the map</source>
        <translation>Показать снимок рядом с картой: щёлкните по нему, чтобы видеть и измерять на карте</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="83"/>
        <source>Pick a photo on the map</source>
        <translation>Выбрать снимок на карте</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="83"/>
        <source>Click a camera or a footprint on the map to open that photo of the folder</source>
        <translation>Щёлкните камеру или контур снимка на карте, чтобы открыть этот снимок папки</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="87"/>
        <source>Map to photo</source>
        <translation>Карта → снимок</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="87"/>
        <source>Click the map to see the point in the open photo and the photos that see it</source>
        <translation>Щёлкните по карте, чтобы увидеть точку на открытом снимке и снимки, которые её видят</translation>
    </message>
    <message>
        <location filename="../plugin.py" line="189"/>
        <source>&amp;DirectGeo</source>
        <translation>&amp;DirectGeo</translation>
    </message>
</context>
<context>
    <name>FootprintsAlgorithm</name>
    <message>
        <location filename="../algorithms/footprints.py" line="61"/>
        <source>Footprints</source>
        <translation>Контуры снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="64"/>
        <source>Footprints written</source>
        <translation>Записано контуров</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="65"/>
        <source>Photos skipped</source>
        <translation>Пропущено снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="110"/>
        <source>{0} footprints, {1} photos skipped</source>
        <translation>Контуров: {0}, пропущено снимков: {1}</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="37"/>
        <source>Photo footprints</source>
        <translation>Контуры снимков на местности</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="38"/>
        <source>Mapping</source>
        <translation>Проецирование на местность</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="41"/>
        <source>The ground outline of every photo, on the metadata ground plane or a DEM, with the calibration&apos;s method (rigorous by default; the paper&apos;s method when the calibration file says so, which also writes each photo&apos;s calibrated basis). Ground sample distance at the image centre and area are in the output; an edge whose rays leave the DEM (or meet no-data) goes on at the height where it left it, an oblique photo&apos;s edge that sees the horizon is cut at the maximum range; both are flagged &apos;clipped&apos;. err_h95_max_m is the largest 95 % horizontal error radius over the outline&apos;s vertices (README &apos;Error bars&apos;; empty when a vertex has none: clipped, grazing or at the horizon). Photos whose metadata cannot give a camera model are named in the log and skipped.</source>
        <translation>Контур каждого снимка на местности — на плоскости земли по метаданным или на ЦМР — методом калибровки (по умолчанию строгим; методом статьи, если так указано в файле калибровки, — тогда записывается и калиброванный базис каждого снимка). В результате — размер пикселя на местности в центре кадра и площадь; край, лучи которого выходят за ЦМР (или попадают в область без данных), продолжается на высоте, где он её покинул, а край наклонного снимка, видящий горизонт, обрезается на максимальной дальности; оба случая отмечаются флагом «clipped». err_h95_max_m — наибольший по вершинам контура радиус горизонтальной ошибки с вероятностью 95 % (README, «Error bars»; пусто, если у вершины его нет: обрезана, луч скользящий или у горизонта). Снимки, по метаданным которых нельзя построить модель камеры, указываются в журнале и пропускаются.</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="57"/>
        <source>Footprint edges whose rays reach farther (or above the horizon) are cut at this horizontal distance from the camera.</source>
        <translation>Края контура, лучи которых уходят дальше (или выше горизонта), обрезаются на этом горизонтальном расстоянии от камеры.</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="61"/>
        <source>Polygon layer, one feature per photo.</source>
        <translation>Полигональный слой, по объекту на снимок.</translation>
    </message>
</context>
<context>
    <name>GeoreferenceAlgorithm</name>
    <message>
        <location filename="../algorithms/georeference.py" line="65"/>
        <source>Cell size (m, 0 = the photo&apos;s own)</source>
        <translation>Размер ячейки (м, 0 — собственный у снимка)</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="70"/>
        <source>Leave out ground hidden behind the DEM</source>
        <translation>Исключить местность, заслонённую рельефом ЦМР</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="81"/>
        <source>Output folder</source>
        <translation>Папка результатов</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="84"/>
        <source>GeoTIFFs written</source>
        <translation>Записано GeoTIFF</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="85"/>
        <source>Photos skipped</source>
        <translation>Пропущено снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="115"/>
        <source>{0} GeoTIFFs written to {1}, {2} photos skipped</source>
        <translation>Записано GeoTIFF: {0} в {1}, пропущено снимков: {2}</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="182"/>
        <source>Cancelled.</source>
        <translation>Отменено.</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="201"/>
        <source>{0}: {1} × {2} cells of {3:.3f} m</source>
        <translation>{0}: {1} × {2} ячеек по {3:.3f} м</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="47"/>
        <source>Georeferenced photos</source>
        <translation>Геопривязанные снимки</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="48"/>
        <source>Mapping</source>
        <translation>Проецирование на местность</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="51"/>
        <source>Each photo as a GeoTIFF on the ground, in the photos&apos; UTM zone, north up: every cell of the output is mapped back into the photo (ground to pixel, lens included, height from the DEM or the metadata ground plane) and sampled bilinearly, so the photo lies in place under its footprint. Cells the photo does not see are transparent (alpha band), and so, on a DEM, is ground hidden from the camera behind higher ground (rigorous method). Tiled, DEFLATE-compressed, with overviews; one file &lt;photo name&gt;.tif per photo (photos whose names differ only by the extension or folder get the extension or folder in their file name).</source>
        <translation>Каждый снимок как GeoTIFF на местности, в зоне UTM снимков, с ориентацией на север: каждая ячейка результата проецируется обратно на снимок (местность → пиксель, с учётом объектива, высота из ЦМР или плоскости земли по метаданным) и интерполируется билинейно, так что снимок ложится на своё место под своим контуром. Ячейки, которых снимок не видит, прозрачны (альфа-канал), как и — на ЦМР — местность, заслонённая от камеры более высоким рельефом (строгий метод). Тайлы, сжатие DEFLATE, пирамиды; по одному файлу &lt;имя снимка&gt;.tif на снимок (снимки, имена которых различаются только расширением или папкой, получают расширение или папку в имени файла).</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="65"/>
        <source>Ground size of the output cells in metres; 0 uses each photo&apos;s ground sample distance at its centre.</source>
        <translation>Размер ячеек результата на местности в метрах; 0 — размер пикселя на местности в центре каждого снимка.</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="70"/>
        <source>With a DEM, cells whose ground the camera cannot see because higher ground lies in front of it (behind a hill, in an oblique photo) are transparent. Off, they show what hides them: a second copy of the hill. The paper method&apos;s line model knows no hiding.</source>
        <translation>При наличии ЦМР ячейки, местность в которых камера не видит из-за более высокого рельефа перед ней (за холмом, на наклонном снимке), прозрачны. Если выключено, в них видно то, что их заслоняет: вторая копия холма. Линейная модель метода статьи заслонений не учитывает.</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="78"/>
        <source>Ground farther from the camera than this (oblique photos) is left out.</source>
        <translation>Местность дальше этого расстояния от камеры (наклонные снимки) исключается.</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="81"/>
        <source>Folder for the GeoTIFFs (created if needed).</source>
        <translation>Папка для GeoTIFF (создаётся при необходимости).</translation>
    </message>
</context>
<context>
    <name>GroundChooser</name>
    <message>
        <location filename="../gui/ground_chooser.py" line="38"/>
        <source>Metadata plane</source>
        <translation>Плоскость по метаданным</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="38"/>
        <source>DEM</source>
        <translation>ЦМР</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="38"/>
        <source>Fixed Z</source>
        <translation>Заданная Z</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="39"/>
        <source>Metadata plane: Z = absolute − relative altitude of each photo; DEM: a raster layer of the project (heights in the photos' vertical reference); Fixed Z: a known height in metres</source>
        <translation>Плоскость по метаданным: Z = абсолютная − относительная высота каждого снимка; ЦМР: растровый слой проекта (высоты в той же системе высот, что и у снимков); заданная Z: известная высота в метрах</translation>
    </message>
</context>
<context>
    <name>GroundToPixelAlgorithm</name>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="53"/>
        <source>Ground points</source>
        <translation>Точки местности</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="58"/>
        <source>Photo field</source>
        <translation>Поле снимка</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="63"/>
        <source>Pixels</source>
        <translation>Пиксели</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="68"/>
        <source>Features written</source>
        <translation>Записано объектов</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="69"/>
        <source>Photos skipped</source>
        <translation>Пропущено снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="76"/>
        <source>The point layer has no CRS.</source>
        <translation>У точечного слоя не задана система координат.</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="81"/>
        <source>Cancelled.</source>
        <translation>Отменено.</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="97"/>
        <source>No field &apos;{0}&apos;.</source>
        <translation>Нет поля «{0}».</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="32"/>
        <source>Ground to pixel</source>
        <translation>Местность → пиксель</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="33"/>
        <source>Mapping</source>
        <translation>Проецирование на местность</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="36"/>
        <source>Where ground points are in the photos: per point and photo the pixel (col to the right, row down from the photo&apos;s top-left corner, pixels of the full photo), the range and whether the photo sees the point (on the image, in front of the camera and, with a DEM, not hidden behind terrain). The point&apos;s height comes from a &apos;z&apos; field, else the geometry&apos;s Z, else the DEM, else each photo&apos;s metadata ground plane. Without PHOTO_FIELD every photo that sees a point gets a row (a point no photo sees gets one row with an empty photo); with it, the named photo only. The exact inverse of &apos;Pixels to ground&apos;, lens included. err_px95 is the radius (pixels) holding 95 % of where the point may really appear, from the calibration&apos;s uncertainty (or the metadata&apos;s class) and, for a height taken from the DEM, DEM_SIGMA (README &apos;Error bars&apos;); empty under the paper method and where it cannot be computed.</source>
        <translation>Где точки местности находятся на снимках: для каждой точки и снимка — пиксель (col вправо, row вниз от верхнего левого угла снимка, в пикселях полного снимка), дальность и видит ли снимок точку (в пределах кадра, перед камерой и, при наличии ЦМР, не заслонена рельефом). Высота точки берётся из поля «z», иначе из Z геометрии, иначе из ЦМР, иначе из плоскости земли по метаданным каждого снимка. Без PHOTO_FIELD строку получает каждый снимок, видящий точку (точка, которую не видит ни один снимок, получает одну строку с пустым снимком); с ним — только указанный снимок. Точное обращение алгоритма «Пиксели → местность», с учётом объектива. err_px95 — радиус (в пикселях), в котором с вероятностью 95 % может оказаться точка на самом деле, по погрешности калибровки (или классу метаданных) и, для высоты из ЦМР, DEM_SIGMA (README, «Error bars»); пусто для метода статьи и там, где его нельзя вычислить.</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="53"/>
        <source>Points in any CRS; heights from a &apos;z&apos; field, the geometry&apos;s Z, the DEM or the metadata ground plane.</source>
        <translation>Точки в любой системе координат; высоты из поля «z», Z геометрии, ЦМР или плоскости земли по метаданным.</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="58"/>
        <source>Optional field naming, per point, the one photo to look in.</source>
        <translation>Необязательное поле, указывающее для каждой точки единственный снимок, в котором её искать.</translation>
    </message>
    <message>
        <location filename="../algorithms/groundtopixel.py" line="63"/>
        <source>The input&apos;s fields with photo, col, row, range_m, visible and err_px95 (same-named input fields are replaced), one feature per point and photo, the input&apos;s geometry.</source>
        <translation>Поля входного слоя и photo, col, row, range_m, visible и err_px95 (одноимённые поля входа заменяются), по объекту на точку и снимок, геометрия входного слоя.</translation>
    </message>
</context>
<context>
    <name>MappingAlgorithm</name>
    <message>
        <location filename="../algorithms/base.py" line="408"/>
        <source>Photos folder</source>
        <translation>Папка снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="414"/>
        <source>Calibration file</source>
        <translation>Файл калибровки</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="420"/>
        <source>DEM</source>
        <translation>ЦМР</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="426"/>
        <source>Output CRS</source>
        <translation>Система координат результата</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="430"/>
        <source>Include sub-folders</source>
        <translation>Включая подпапки</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="434"/>
        <source>Camera height</source>
        <translation>Высота камеры</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="443"/>
        <source>Take-off ground height (m)</source>
        <translation>Высота земли в точке взлёта (м)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="448"/>
        <source>Default flying height (m)</source>
        <translation>Высота полёта по умолчанию (м)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="455"/>
        <source>Yaw angle</source>
        <translation>Угол рыскания</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="494"/>
        <source>Maximum range (m)</source>
        <translation>Максимальная дальность (м)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="571"/>
        <source>Cancelled.</source>
        <translation>Отменено.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="507"/>
        <source>None of the photos could be read.</source>
        <translation>Не удалось прочитать ни одного снимка.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="513"/>
        <source>{0} photos without a relative altitude fly {1:.2f} m above the take-off ground (FLYING_HEIGHT)</source>
        <translation>Снимков без относительной высоты: {0}; для них высота над землёй в точке взлёта {1:.2f} м (FLYING_HEIGHT)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="539"/>
        <source>Camera heights: take-off ground {0:.2f} m + relative altitude</source>
        <translation>Высоты камеры: земля в точке взлёта {0:.2f} м + относительная высота</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="548"/>
        <source>{0} photos, method {1}, working in EPSG:{2}</source>
        <translation>Снимков: {0}, метод {1}, расчёт в EPSG:{2}</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="565"/>
        <source>Skipped {0}: {1}</source>
        <translation>Пропущен {0}: {1}</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="400"/>
        <source>Absolute altitude (as recorded)</source>
        <translation>Абсолютная высота (как записана)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="400"/>
        <source>Take-off height + relative altitude</source>
        <translation>Высота точки взлёта + относительная высота</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="403"/>
        <source>The calibration&apos;s (else gimbal yaw)</source>
        <translation>Из калибровки (иначе рыскание подвеса)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="403"/>
        <source>Gimbal yaw</source>
        <translation>Рыскание подвеса</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="403"/>
        <source>Flight (aircraft) yaw</source>
        <translation>Рыскание аппарата (полётное)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="408"/>
        <source>The folder of JPEG photos (a script may also give one photo&apos;s path). PHOTO_PATTERN picks one photo or a subset.</source>
        <translation>Папка снимков JPEG (скрипт может указать и путь к одному снимку). PHOTO_PATTERN выбирает один снимок или часть снимков.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="414"/>
        <source>A calibration file from &apos;Calibrate camera from reference photos&apos;. Without it the rigorous model uses the metadata as it is.</source>
        <translation>Файл калибровки, полученный алгоритмом «Калибровка камеры по эталонным снимкам». Без него строгая модель использует метаданные как есть.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="420"/>
        <source>A terrain or surface model (any CRS; heights in the vertical reference of the photos' altitudes). Without it the ground is the horizontal plane at the take-off height of each photo (absolute − relative altitude).</source>
        <translation>Цифровая модель рельефа или поверхности (любая система координат; высоты в той же системе высот, что и высоты снимков). Без неё местность — горизонтальная плоскость на высоте точки взлёта каждого снимка (абсолютная − относительная высота).</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="426"/>
        <source>CRS of the output layer. Default: the WGS 84 / UTM zone of the first photo.</source>
        <translation>Система координат выходного слоя. По умолчанию — WGS 84 / зона UTM первого снимка.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="430"/>
        <source>Also use the photos of every sub-folder.</source>
        <translation>Использовать также снимки всех подпапок.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="434"/>
        <source>Absolute altitude as the drone wrote it (AbsoluteAltitude, else the GPS altitude), or the take-off ground height (TAKEOFF_Z; else the DEM under the photo with the lowest relative altitude) plus the relative altitude, for a DEM in another vertical reference.</source>
        <translation>Абсолютная высота, как её записал БПЛА (AbsoluteAltitude, иначе высота GPS), или высота земли в точке взлёта (TAKEOFF_Z; иначе ЦМР под снимком с наименьшей относительной высотой) плюс относительная высота — для ЦМР в другой системе высот.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="443"/>
        <source>Ground height at the take-off point, for the take-off + relative mode.</source>
        <translation>Высота земли в точке взлёта, для режима «точка взлёта + относительная высота».</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="448"/>
        <source>The camera&apos;s height above the take-off ground, for photos whose metadata has no relative altitude (older DJI cameras): used as their relative altitude, with the take-off + relative mode (ALTITUDE, TAKEOFF_Z or a DEM).</source>
        <translation>Высота камеры над землёй в точке взлёта для снимков, в метаданных которых нет относительной высоты (старые камеры DJI): используется как их относительная высота в режиме «точка взлёта + относительная высота» (ALTITUDE, TAKEOFF_Z или ЦМР).</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="455"/>
        <source>Which yaw the rigorous model uses: the calibration&apos;s choice (the gimbal&apos;s without a calibration), the gimbal&apos;s (GimbalYawDegree) or the aircraft&apos;s (FlightYawDegree).</source>
        <translation>Какой угол рыскания использует строгая модель: выбранный калибровкой (без калибровки — подвеса), подвеса (GimbalYawDegree) или аппарата (FlightYawDegree).</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="467"/>
        <source>Pixel σ for error bars (px)</source>
        <translation>σ пикселя для оценки точности (пкс)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="467"/>
        <source>How far a given pixel may be from the one meant (1 σ, pixels); default 0.5 px, a point picked by eye on a sharp photo.</source>
        <translation>Насколько заданный пиксель может отстоять от подразумеваемого (1 σ, в пикселях); по умолчанию 0,5 пкс — точка, указанная на глаз на резком снимке.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="474"/>
        <source>DEM height σ for error bars (m)</source>
        <translation>σ высоты ЦМР для оценки точности (м)</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="474"/>
        <source>The DEM's height error (1 σ, metres) in the error bars; default 1 m. Use your DEM's stated accuracy (σ ≈ LE90 / 1.645): a drone survey's DSM 0.05–0.2 m, Copernicus GLO-30 about 2.4 m, SRTM about 5–10 m.</source>
        <translation>Ошибка высоты ЦМР (1 σ, в метрах) в оценке точности; по умолчанию 1 м. Укажите заявленную точность своей ЦМР (σ ≈ LE90 / 1,645): ЦМП по съёмке с БПЛА — 0,05–0,2 м, Copernicus GLO-30 — около 2,4 м, SRTM — около 5–10 м.</translation>
    </message>
</context>
<context>
    <name>PhotoBar</name>
    <message>
        <location filename="../gui/photo_bar.py" line="32"/>
        <source>Folder…</source>
        <translation>Папка…</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="32"/>
        <source>open a folder of photos</source>
        <translation>открыть папку снимков</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="34"/>
        <source>Photo…</source>
        <translation>Снимок…</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="34"/>
        <source>open a photo file (its folder becomes the list)</source>
        <translation>открыть файл снимка (его папка станет списком)</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="37"/>
        <source>The photos of the folder</source>
        <translation>Снимки папки</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="42"/>
        <source>Fit</source>
        <translation>Целиком</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="42"/>
        <source>show the whole photo (wheel: zoom, drag: pan)</source>
        <translation>показать снимок целиком (колесо — масштаб, перетаскивание — сдвиг)</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="44"/>
        <source>Photo on the map</source>
        <translation>Снимок на карте</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="44"/>
        <source>draw the photo on the map, where the calibration and the ground put it</source>
        <translation>нарисовать снимок на карте там, куда его помещают калибровка и модель местности</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="72"/>
        <source>Folder of photos</source>
        <translation>Папка снимков</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="78"/>
        <source>Photo</source>
        <translation>Снимок</translation>
    </message>
    <message>
        <location filename="../gui/photo_bar.py" line="78"/>
        <source>JPEG photos (*.jpg *.jpeg *.JPG *.JPEG);;All files (*)</source>
        <translation>Снимки JPEG (*.jpg *.jpeg *.JPG *.JPEG);;Все файлы (*)</translation>
    </message>
</context>
<context>
    <name>PhotoDock</name>
    <message>
        <location filename="../gui/calibrate_task.py" line="71"/>
        <source>The DirectGeo Processing provider is not loaded.</source>
        <translation>Провайдер обработки DirectGeo не загружен.</translation>
    </message>
    <message>
        <location filename="../gui/calibrate_task.py" line="73"/>
        <source>Calibrating the camera…</source>
        <translation>Калибровка камеры…</translation>
    </message>
    <message>
        <location filename="../gui/calibrate_task.py" line="73"/>
        <source>Cancel</source>
        <translation>Отмена</translation>
    </message>
    <message>
        <location filename="../gui/calibrate_task.py" line="93"/>
        <source>Calibration cancelled: no file written.</source>
        <translation>Калибровка отменена: файл не записан.</translation>
    </message>
    <message>
        <location filename="../gui/calibrate_task.py" line="95"/>
        <source>The calibration failed.</source>
        <translation>Калибровка не удалась.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="63"/>
        <source>{0} is not a control-point layer (fields photo, col, row).</source>
        <translation>{0} — не слой опорных точек (поля photo, col, row).</translation>
    </message>
    <message>
        <location filename="../gui/map_point.py" line="28"/>
        <source>Open a folder of photos with GPS positions first.</source>
        <translation>Сначала откройте папку снимков с GPS-координатами.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="87"/>
        <source>DirectGeo control points</source>
        <translation>Опорные точки DirectGeo</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="93"/>
        <source>New control-point layer {0}.</source>
        <translation>Новый слой опорных точек {0}.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="113"/>
        <source>Now click the same place on the map (the cross: where the mapping puts it). Esc cancels.</source>
        <translation>Теперь щёлкните то же место на карте (крестик — куда его помещает проецирование). Esc — отмена.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="150"/>
        <source>Ground point {0}: now click it in the photo (the crosshair: where the mapping puts it). Esc cancels.</source>
        <translation>Точка местности {0}: теперь щёлкните её на снимке (перекрестие — куда её помещает проецирование). Esc — отмена.</translation>
    </message>
    <message>
        <location filename="../gui/control_tab.py" line="119"/>
        <source>Choose a control-point layer or make a new one first.</source>
        <translation>Сначала выберите слой опорных точек или создайте новый.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="188"/>
        <source>No ground height at that map point (off the DEM): choose another ground or a fixed Z.</source>
        <translation>В этой точке карты нет высоты местности (вне ЦМР): выберите другую модель местности или заданную Z.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="192"/>
        <source>GCP {0}</source>
        <translation>ОТ {0}</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="194"/>
        <source>{0} added in {1} (col {2:.1f}, row {3:.1f}, Z {4:.2f} m).</source>
        <translation>{0} добавлена на {1} (столбец {2:.1f}, строка {3:.1f}, Z {4:.2f} м).</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="205"/>
        <source>{0} cannot be edited.</source>
        <translation>{0} не удаётся редактировать.</translation>
    </message>
    <message>
        <location filename="../gui/control_flow.py" line="220"/>
        <source>Select a control point of this photo to move it.</source>
        <translation>Выберите опорную точку этого снимка, чтобы переместить её.</translation>
    </message>
    <message>
        <location filename="../gui/control_tab.py" line="139"/>
        <source>{0}: RMS {1} → {2} on {3} points; leave-one-photo-out RMS {4}. Residual vectors × {5:g} on the map.</source>
        <translation>{0}: СКО {1} → {2} по {3} точкам; СКО скользящего контроля по снимкам {4}. Векторы невязок на карте × {5:g}.</translation>
    </message>
    <message>
        <location filename="../gui/control_tab.py" line="172"/>
        <source>{0:.2f} m ({1:.1f} px)</source>
        <translation>{0:.2f} м ({1:.1f} пкс)</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="65"/>
        <source>The reference-footprint layer (fields photo, corner_order)</source>
        <translation>Слой эталонных полигонов (поля photo, corner_order)</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="68"/>
        <source>New layer</source>
        <translation>Новый слой</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="68"/>
        <source>a new reference-footprint GeoPackage beside the photos</source>
        <translation>новый GeoPackage эталонных полигонов рядом со снимками</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="71"/>
        <source>Draw footprints</source>
        <translation>Оцифровать контуры</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="71"/>
        <source>click the ground point of the marked photo corner on the map, four times; Backspace takes the last one back</source>
        <translation>щёлкните на карте точку местности отмеченного угла кадра, четыре раза; Backspace отменяет последнюю</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="77"/>
        <source>Rigorous</source>
        <translation>Строгий</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="77"/>
        <source>Paper</source>
        <translation>По статье</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="79"/>
        <source>The calibration method</source>
        <translation>Метод калибровки</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="80"/>
        <source>Calibrate</source>
        <translation>Калибровать</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="80"/>
        <source>calibrate the camera from these footprints</source>
        <translation>откалибровать камеру по этим контурам</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="127"/>
        <source>{0} has no field &apos;photo&apos;.</source>
        <translation>В {0} нет поля «photo».</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="140"/>
        <source>DirectGeo reference footprints</source>
        <translation>Эталонные полигоны DirectGeo</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="177"/>
        <source>Choose a footprint layer (or a new one) and a photo first.</source>
        <translation>Сначала выберите слой контуров (или создайте новый) и снимок.</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="205"/>
        <source>Footprint of {0} drawn.</source>
        <translation>Контур {0} оцифрован.</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="217"/>
        <source>Click the ground point of the photo&apos;s {0} corner on the map ({1} of 4).</source>
        <translation>Щёлкните на карте точку местности угла {0} снимка ({1} из 4).</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="231"/>
        <source>Choose a footprint layer first.</source>
        <translation>Сначала выберите слой контуров.</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="248"/>
        <source>{0}: RMS footprint residual {1:.2f} m on {2} photos.</source>
        <translation>{0}: СКО невязок контуров {1:.2f} м по {2} снимкам.</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="170"/>
        <source>No DEM layer in the project: the ground is the metadata plane.</source>
        <translation>В проекте нет слоя ЦМР: местность — плоскость по метаданным.</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="175"/>
        <source>{0} The ground is the metadata plane.</source>
        <translation>{0} Местность — плоскость по метаданным.</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="184"/>
        <source>DEM {0}</source>
        <translation>ЦМР {0}</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="186"/>
        <source>fixed Z = {0:.2f} m</source>
        <translation>заданная Z = {0:.2f} м</translation>
    </message>
    <message>
        <location filename="../gui/ground_chooser.py" line="187"/>
        <source>metadata plane</source>
        <translation>плоскость по метаданным</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="21"/>
        <source>&lt;b&gt;Point {0}&lt;/b&gt; · {1} · col {2:.2f}, row {3:.2f}</source>
        <translation>&lt;b&gt;Точка {0}&lt;/b&gt; · {1} · столбец {2:.2f}, строка {3:.2f}</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="21"/>
        <source>X {0:.3f}, Y {1:.3f}, Z {2:.3f} m · EPSG:{3}</source>
        <translation>X {0:.3f}, Y {1:.3f}, Z {2:.3f} м · EPSG:{3}</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="21"/>
        <source>lat {0:.7f}°, lon {1:.7f}°</source>
        <translation>шир. {0:.7f}°, долг. {1:.7f}°</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="21"/>
        <source>range {0:.1f} m · {1} · {2}</source>
        <translation>дальность {0:.1f} м · {1} · {2}</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="33"/>
        <source>Perimeter</source>
        <translation>Периметр</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="33"/>
        <source>Total</source>
        <translation>Длина</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="34"/>
        <source>&lt;b&gt;{0}: {1:.2f} m&lt;/b&gt; (grid {2:.2f} m)</source>
        <translation>&lt;b&gt;{0}: {1:.2f} м&lt;/b&gt; (на плоскости {2:.2f} м)</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="37"/>
        <source>&lt;b&gt;Area: {0:.2f} m²&lt;/b&gt; (grid {1:.2f} m²)</source>
        <translation>&lt;b&gt;Площадь: {0:.2f} м²&lt;/b&gt; (на плоскости {1:.2f} м²)</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="39"/>
        <source>{0}→{1}: {2:.2f} m (grid {3:.2f} m)</source>
        <translation>{0}→{1}: {2:.2f} м (на плоскости {3:.2f} м)</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="42"/>
        <source>&lt;i&gt;Horizontal, on the WGS 84 ellipsoid; grid: in the UTM plane.&lt;/i&gt;</source>
        <translation>&lt;i&gt;Горизонтальные, на эллипсоиде WGS 84; «на плоскости» — в проекции UTM.&lt;/i&gt;</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="46"/>
        <source>&lt;b&gt;Map point&lt;/b&gt; X {0:.3f}, Y {1:.3f}</source>
        <translation>&lt;b&gt;Точка карты&lt;/b&gt; X {0:.3f}, Y {1:.3f}</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="51"/>
        <source> → col {0:.2f}, row {1:.2f} of {2}</source>
        <translation> → столбец {0:.2f}, строка {1:.2f} на {2}</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="54"/>
        <source>not on {0}</source>
        <translation>не на {0}</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="57"/>
        <source>Click the photo: the ground point appears on the map. Click again to measure; click the first point again (or Close) for an area. The map → photo tool shows a map point in the photos.</source>
        <translation>Щёлкните по снимку: точка местности появится на карте. Следующие щелчки измеряют; щелчок по первой точке (или «Замкнуть») даёт площадь. Инструмент «Карта → снимок» показывает точку карты на снимках.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="82"/>
        <source>{0} lies off the DEM: no footprint on this ground.</source>
        <translation>{0} вне ЦМР: на этой модели местности контура нет.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="84"/>
        <source>{0} lies off the DEM and sees the horizon: no footprint on this ground.</source>
        <translation>{0} вне ЦМР и видит горизонт: на этой модели местности контура нет.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="87"/>
        <source>{0}: no footprint on this ground: its rays miss it within {1:.0f} m.</source>
        <translation>{0}: на этой модели местности контура нет: лучи не встречают её в пределах {1:.0f} м.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="91"/>
        <source>{0}: the footprint is partly off the DEM and sees the horizon; it is cut at {1:.0f} m.</source>
        <translation>{0}: контур частично вне ЦМР и видит горизонт; он обрезан на {1:.0f} м.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="94"/>
        <source>{0}: the footprint is partly off the DEM; beyond the DEM it is drawn on a level plane.</source>
        <translation>{0}: контур частично вне ЦМР; за пределами ЦМР он построен на горизонтальной плоскости.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="97"/>
        <source>{0}: the footprint sees the horizon; it is cut at {1:.0f} m.</source>
        <translation>{0}: контур видит горизонт; он обрезан на {1:.0f} м.</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="113"/>
        <source>{0}: the fixed Z ({1:.2f} m) is {2:.0f} m from this photo&apos;s metadata ground ({3:.2f} m); is it this site&apos;s height?</source>
        <translation>{0}: заданная Z ({1:.2f} м) отличается на {2:.0f} м от земли по метаданным этого снимка ({3:.2f} м); это высота именно этого участка?</translation>
    </message>
    <message>
        <location filename="../gui/map_point.py" line="30"/>
        <source>The map has no coordinate reference system: set the project's CRS (Project › Properties › CRS) to use the map with the photos.</source>
        <translation>У карты нет системы координат: задайте СК проекта (Проект › Свойства › Система координат), чтобы работать с картой и снимками.</translation>
    </message>
    <message>
        <location filename="../gui/map_point.py" line="40"/>
        <source>This map point has no coordinates in the photos&apos; UTM zone.</source>
        <translation>У этой точки карты нет координат в зоне UTM снимков.</translation>
    </message>
    <message>
        <location filename="../gui/map_target.py" line="94"/>
        <source>The map point is at col {0:.1f}, row {1:.1f} of {2}.</source>
        <translation>Точка карты — столбец {0:.1f}, строка {1:.1f} на {2}.</translation>
    </message>
    <message>
        <location filename="../gui/map_target.py" line="98"/>
        <source>The map point is outside {0} (col {1:.0f}, row {2:.0f}).</source>
        <translation>Точка карты вне {0} (столбец {1:.0f}, строка {2:.0f}).</translation>
    </message>
    <message>
        <location filename="../gui/map_target.py" line="100"/>
        <source>The map point is behind the camera of {0}.</source>
        <translation>Точка карты позади камеры {0}.</translation>
    </message>
    <message>
        <location filename="../gui/map_target.py" line="102"/>
        <source>No ground height at the map point (off the DEM).</source>
        <translation>В точке карты нет высоты местности (вне ЦМР).</translation>
    </message>
    <message>
        <location filename="../gui/photo_drawing.py" line="28"/>
        <source>{0} cannot be mapped: {1}</source>
        <translation>{0} не удаётся спроецировать: {1}</translation>
    </message>
    <message>
        <location filename="../gui/map_target.py" line="115"/>
        <source>Open a folder of photos first.</source>
        <translation>Сначала откройте папку снимков.</translation>
    </message>
    <message>
        <location filename="../gui/map_target.py" line="123"/>
        <source>No photo of the folder here (click a camera or a footprint).</source>
        <translation>Здесь нет снимков папки (щёлкните камеру или контур снимка).</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="34"/>
        <source>DirectGeo points</source>
        <translation>Точки DirectGeo</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="57"/>
        <source>No ground at col {0:.1f}, row {1:.1f}: the ray passes above the horizon, beyond the range or off the DEM.</source>
        <translation>Нет местности в столбце {0:.1f}, строке {1:.1f}: луч проходит выше горизонта, дальше предельной дальности или вне ЦМР.</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="75"/>
        <source>A polygon needs three points.</source>
        <translation>Для полигона нужны три точки.</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="121"/>
        <source>GeoPackage for the points</source>
        <translation>GeoPackage для точек</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="121"/>
        <source>GeoPackage (*.gpkg)</source>
        <translation>GeoPackage (*.gpkg)</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="141"/>
        <source>These points are saved already.</source>
        <translation>Эти точки уже сохранены.</translation>
    </message>
    <message>
        <location filename="../gui/measure_flow.py" line="152"/>
        <source>{0} point(s) appended to {1}.</source>
        <translation>Добавлено точек в {1}: {0}.</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="65"/>
        <source>DirectGeo photo</source>
        <translation>DirectGeo: снимок</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="82"/>
        <source>Control points</source>
        <translation>Опорные точки</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="83"/>
        <source>Ground control points picked in the photo and on the map; calibrate from them</source>
        <translation>Опорные точки, указанные на снимке и на карте; калибровка по ним</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="86"/>
        <source>Footprints</source>
        <translation>Контуры снимков</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="87"/>
        <source>Reference footprints drawn on the map, corner by corner; calibrate from them</source>
        <translation>Эталонные полигоны, оцифрованные на карте по углам; калибровка по ним</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="142"/>
        <source>Open a folder or a photo, or pick a photo on the map.

Click the photo to see the ground point on the map; successive clicks measure.</source>
        <translation>Откройте папку или снимок либо выберите снимок на карте.

Щёлкните по снимку, чтобы увидеть точку местности на карте; последующие щелчки измеряют.</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="168"/>
        <source>Setup</source>
        <translation>Настройка</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="169"/>
        <source>The calibration and the ground</source>
        <translation>Калибровка и модель местности</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="205"/>
        <source>{0} The project&apos;s calibration is not used.</source>
        <translation>{0} Калибровка проекта не используется.</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="230"/>
        <source>No JPEG photos (.jpg, .jpeg) in {0}.</source>
        <translation>Нет снимков JPEG (.jpg, .jpeg) в {0}.</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="232"/>
        <source>None of the photos of {0} has a GPS position.</source>
        <translation>Ни у одного снимка в {0} нет GPS-координат.</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="263"/>
        <source>{0}: cannot decode the image ({1})</source>
        <translation>{0}: не удаётся декодировать изображение ({1})</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="311"/>
        <source>Calibration {0} ({1} method).</source>
        <translation>Калибровка {0} (метод {1}).</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="355"/>
        <source>{0} point(s) dropped: their rays miss the new ground.</source>
        <translation>Отброшено точек: {0} — их лучи не встречают новую модель местности.</translation>
    </message>
    <message>
        <location filename="../gui/photo_dock.py" line="379"/>
        <source>Drawing footprints: click the marked corner&apos;s ground point on the map.</source>
        <translation>Оцифровка контуров: щёлкните на карте точку местности отмеченного угла.</translation>
    </message>
    <message>
        <location filename="../gui/control_points.py" line="186"/>
        <source>DirectGeo: add control point</source>
        <translation>DirectGeo: добавление опорной точки</translation>
    </message>
    <message>
        <location filename="../gui/control_points.py" line="192"/>
        <source>DirectGeo: move control point</source>
        <translation>DirectGeo: перемещение опорной точки</translation>
    </message>
    <message>
        <location filename="../gui/control_points.py" line="198"/>
        <source>DirectGeo: delete control point</source>
        <translation>DirectGeo: удаление опорной точки</translation>
    </message>
    <message>
        <location filename="../gui/footprint_tab.py" line="202"/>
        <source>DirectGeo: reference footprint</source>
        <translation>DirectGeo: эталонный полигон</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="67"/>
        <source>no error bar ({0})</source>
        <translation>нет оценки точности ({0})</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="67"/>
        <source>not computable</source>
        <translation>не вычисляется</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="69"/>
        <source>&lt;b&gt;± {0:.2f} m&lt;/b&gt; (95 %, horizontal)</source>
        <translation>&lt;b&gt;± {0:.2f} м&lt;/b&gt; (95 %, в плане)</translation>
    </message>
    <message>
        <location filename="../gui/info_text.py" line="71"/>
        <source> · Z ± {0:.2f} m</source>
        <translation> · Z ± {0:.2f} м</translation>
    </message>
</context>
<context>
    <name>PhotoMetadataAlgorithm</name>
    <message>
        <location filename="../algorithms/photometadata.py" line="51"/>
        <source>Read photo metadata</source>
        <translation>Чтение метаданных снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="52"/>
        <source>Photos</source>
        <translation>Снимки</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="55"/>
        <source>Reads the EXIF and DJI XMP metadata of drone photos (the file headers only, never the pixels) into a point layer at the camera positions (EPSG:4326): position, absolute and relative altitude, gimbal and flight angles (degrees, DJI&apos;s conventions), focal lengths, image size, camera model, the camera&apos;s UTM position and the interior orientation DirectGeo will use (fx, fy, cx, cy in pixels, and its source). A photo that cannot be read is reported by name and skipped; missing values are NULL and explained in the &apos;warnings&apos; field.</source>
        <translation>Читает метаданные EXIF и DJI XMP снимков с БПЛА (только заголовки файлов, без пикселей) в точечный слой в точках фотографирования (EPSG:4326): координаты, абсолютная и относительная высота, углы подвеса и аппарата (в градусах, в соглашениях DJI), фокусные расстояния, размер изображения, модель камеры, координаты камеры в UTM и элементы внутреннего ориентирования, которые использует DirectGeo (fx, fy, cx, cy в пикселях и их источник). Нечитаемый снимок указывается по имени и пропускается; отсутствующие значения — NULL, причина — в поле «warnings».</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="67"/>
        <source>Photos folder</source>
        <translation>Папка снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="67"/>
        <source>A folder of JPEG photos (a script may also give one photo&apos;s path). PHOTO_PATTERN picks one photo or a subset.</source>
        <translation>Папка снимков JPEG (скрипт может указать и путь к одному снимку). PHOTO_PATTERN выбирает один снимок или часть снимков.</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="72"/>
        <source>Include sub-folders</source>
        <translation>Включая подпапки</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="72"/>
        <source>Also read the photos of every sub-folder.</source>
        <translation>Читать также снимки всех подпапок.</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="76"/>
        <source>Photo metadata</source>
        <translation>Метаданные снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="76"/>
        <source>Point layer, one feature per readable photo (photos without a GPS position get an empty geometry).</source>
        <translation>Точечный слой, по объекту на каждый читаемый снимок (у снимков без GPS-координат геометрия пустая).</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="80"/>
        <source>Photos read</source>
        <translation>Прочитано снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="81"/>
        <source>Photos skipped</source>
        <translation>Пропущено снимков</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="89"/>
        <source>Reading {0} photos</source>
        <translation>Чтение снимков: {0}</translation>
    </message>
    <message>
        <location filename="../algorithms/photometadata.py" line="101"/>
        <source>{0} photos read, {1} skipped</source>
        <translation>Прочитано снимков: {0}, пропущено: {1}</translation>
    </message>
</context>
<context>
    <name>PhotoView</name>
    <message>
        <location filename="../gui/photo_view.py" line="146"/>
        <source>not an image</source>
        <translation>не изображение</translation>
    </message>
    <message>
        <location filename="../gui/photo_view.py" line="148"/>
        <source>{0} × {1} pixels: too large to show</source>
        <translation>{0} × {1} пикселей: слишком большое для показа</translation>
    </message>
    <message>
        <location filename="../gui/photo_view.py" line="156"/>
        <source>cannot decode the image</source>
        <translation>не удаётся декодировать изображение</translation>
    </message>
    <message>
        <location filename="../gui/photo_view.py" line="464"/>
        <source>loading full resolution…</source>
        <translation>загрузка в полном разрешении…</translation>
    </message>
</context>
<context>
    <name>PixelsToGroundAlgorithm</name>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="79"/>
        <source>Pixels</source>
        <translation>Пиксели</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="83"/>
        <source>Known ground</source>
        <translation>Что известно о местности</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="90"/>
        <source>Known coordinate value (m)</source>
        <translation>Значение известной координаты (м)</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="95"/>
        <source>DEM</source>
        <translation>ЦМР</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="102"/>
        <source>Ground points</source>
        <translation>Точки местности</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="107"/>
        <source>Points written</source>
        <translation>Записано точек</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="108"/>
        <source>Rows skipped</source>
        <translation>Пропущено строк</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="115"/>
        <source>KNOWN {0} needs a VALUE.</source>
        <translation>Для KNOWN {0} нужно значение VALUE.</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="123"/>
        <source>The pixel table lacks the field(s) {0}.</source>
        <translation>В таблице пикселей нет полей: {0}.</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="156"/>
        <source>{0} has the same name as {1}; using the latter</source>
        <translation>{0} называется так же, как {1}; используется второй</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="165"/>
        <source>{0} pixel rows of {1} skipped with the photo</source>
        <translation>Строк пикселей {1}, пропущенных вместе со снимком: {0}</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="169"/>
        <source>Skipped {0} pixel rows of {1}: no such photo in the folder (or it could not be read)</source>
        <translation>Пропущено строк пикселей {1}: {0} — такого снимка нет в папке (или его не удалось прочитать)</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="185"/>
        <source>Skipped {0} pixel rows of {1}: {2}</source>
        <translation>Пропущено строк пикселей {1}: {0} — {2}</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="191"/>
        <source>{0} points written, {1} rows skipped</source>
        <translation>Записано точек: {0}, пропущено строк: {1}</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="47"/>
        <source>Metadata ground plane</source>
        <translation>Плоскость земли по метаданным</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="47"/>
        <source>Fixed Z (formula 9)</source>
        <translation>Заданная Z (формула 9)</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="47"/>
        <source>Fixed X (formula 7)</source>
        <translation>Заданная X (формула 7)</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="47"/>
        <source>Fixed Y (formula 8)</source>
        <translation>Заданная Y (формула 8)</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="54"/>
        <source>Pixels to ground</source>
        <translation>Пиксели → местность</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="55"/>
        <source>Mapping</source>
        <translation>Проецирование на местность</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="58"/>
        <source>Ground coordinates (x, y in the output CRS — the UTM zone of the photos unless TARGET_CRS is given —, z and lat/lon) of pixels given as rows 'photo, col, row' of a table, a layer or a CSV file. col goes right and row down from the photo's top-left corner (the centre of the top-left pixel is 0.5, 0.5). The ground is the metadata plane, a DEM, or a known Z, X or Y (the paper's formulas 9, 7, 8; X and Y in the photos' UTM zone). A pixel outside the image or whose ray misses the ground (above the horizon, off the DEM) is kept with an empty geometry and a 'flags' text; rows naming a photo that is not in the folder are skipped and counted. Every point gets an error bar (README 'Error bars'): err_h95_m, the radius holding 95 % of its horizontal error, the 95 % ellipse (err_major_m, err_minor_m, err_azimuth_deg clockwise from the UTM grid's north) and on a DEM err_z95_m, propagated from the calibration's uncertainty (or the metadata's class without one), the pixel's σ (PIXEL_SIGMA) and the DEM's (DEM_SIGMA); empty, with a flag, where the ray grazes the ground or nears the horizon.</source>
        <translation>Координаты местности (x, y в системе координат результата — зоне UTM снимков, если не задана TARGET_CRS, — z и широта/долгота) пикселей, заданных строками «photo, col, row» таблицы, слоя или файла CSV. col отсчитывается вправо, row — вниз от верхнего левого угла снимка (центр верхнего левого пикселя — 0.5, 0.5). Местность — плоскость по метаданным, ЦМР или известная координата Z, X или Y (формулы 9, 7, 8 статьи; X и Y в зоне UTM снимков). Пиксель вне кадра или с лучом, не встречающим местность (выше горизонта, вне ЦМР), сохраняется с пустой геометрией и текстом в поле «flags»; строки со снимком, которого нет в папке, пропускаются и подсчитываются. Каждая точка получает оценку точности (README, «Error bars»): err_h95_m — радиус, содержащий её горизонтальную ошибку с вероятностью 95 %, эллипс 95 % (err_major_m, err_minor_m, err_azimuth_deg по часовой стрелке от севера сетки UTM) и на ЦМР err_z95_m, распространённые из погрешности калибровки (без неё — из класса метаданных), σ пикселя (PIXEL_SIGMA) и σ ЦМР (DEM_SIGMA); пусто, с флагом, там, где луч идёт по касательной к местности или близок к горизонту.</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="79"/>
        <source>Table, layer or CSV file with the fields photo (file name, with or without extension), col and row (pixels of the full-size photo).</source>
        <translation>Таблица, слой или файл CSV с полями photo (имя файла, с расширением или без), col и row (пиксели полноразмерного снимка).</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="83"/>
        <source>What is known of the ground point: the metadata ground plane (Z = absolute − relative altitude, the take-off height), a DEM, or one coordinate (Z, X or Y) given in VALUE.</source>
        <translation>Что известно о точке местности: плоскость земли по метаданным (Z = абсолютная − относительная высота, высота точки взлёта), ЦМР или одна координата (Z, X или Y), заданная в VALUE.</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="90"/>
        <source>The known Z (height), X (easting) or Y (northing), in metres in the photos&apos; UTM zone, for KNOWN 2, 3 or 4.</source>
        <translation>Известная Z (высота), X (восточная) или Y (северная) координата в метрах в зоне UTM снимков, для KNOWN 2, 3 или 4.</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="95"/>
        <source>Terrain or surface model for KNOWN 1 (any CRS; heights in the vertical reference of the photos&apos; altitudes).</source>
        <translation>Модель рельефа или поверхности для KNOWN 1 (любая система координат; высоты в той же системе высот, что и у снимков).</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="98"/>
        <source>Rays that do not meet the ground within this distance are flagged.</source>
        <translation>Лучи, не встречающие местность в пределах этого расстояния, отмечаются флагом.</translation>
    </message>
    <message>
        <location filename="../algorithms/pixelstoground.py" line="102"/>
        <source>Point layer: photo, col, row, x, y, z, lat, lon, range_m, method, flags, err_h95_m, err_major_m, err_minor_m, err_azimuth_deg, err_z95_m and the input&apos;s other fields.</source>
        <translation>Точечный слой: photo, col, row, x, y, z, lat, lon, range_m, method, flags, err_h95_m, err_major_m, err_minor_m, err_azimuth_deg, err_z95_m и остальные поля входа.</translation>
    </message>
</context>
<context>
    <name>ResultsPanel</name>
    <message>
        <location filename="../gui/results_panel.py" line="55"/>
        <source>Copy</source>
        <translation>Копировать</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="55"/>
        <source>copy the coordinates and the measurement</source>
        <translation>скопировать координаты и результат измерения</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="57"/>
        <source>Close</source>
        <translation>Замкнуть</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="57"/>
        <source>close the polygon and measure its area (or click the first point again)</source>
        <translation>замкнуть полигон и измерить его площадь (или щёлкните первую точку ещё раз)</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="60"/>
        <source>Undo</source>
        <translation>Отменить</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="60"/>
        <source>remove the last point</source>
        <translation>удалить последнюю точку</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="62"/>
        <source>Clear</source>
        <translation>Очистить</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="62"/>
        <source>forget the points and the map point</source>
        <translation>забыть точки и точку карты</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="64"/>
        <source>Save points</source>
        <translation>Сохранить точки</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="64"/>
        <source>append the points to a layer with the fields of &apos;Pixels to ground&apos;</source>
        <translation>добавить точки в слой с полями алгоритма «Пиксели → местность»</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="69"/>
        <source>Save points to a memory layer</source>
        <translation>Сохранить точки во временный слой</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="71"/>
        <source>Save points to a GeoPackage…</source>
        <translation>Сохранить точки в GeoPackage…</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="90"/>
        <source>Points</source>
        <translation>Точки</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="125"/>
        <source>{0} · {1:.0f} m · col {2:.0f}, row {3:.0f}</source>
        <translation>{0} · {1:.0f} м · столбец {2:.0f}, строка {3:.0f}</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="127"/>
        <source>Camera {0:.1f} m from the map point; the point is at col {1:.1f}, row {2:.1f}</source>
        <translation>Камера в {0:.1f} м от точки карты; точка — столбец {1:.1f}, строка {2:.1f}</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="132"/>
        <source>Photos here ({0})</source>
        <translation>Снимки здесь ({0})</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="132"/>
        <source>Photos here</source>
        <translation>Снимки здесь</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="135"/>
        <source>Click the map with the map → photo tool: the photos that see that point.</source>
        <translation>Щёлкните по карте инструментом «Карта → снимок»: здесь появятся снимки, которые видят эту точку.</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="138"/>
        <source>No photo of the folder sees the map point.</source>
        <translation>Ни один снимок папки не видит точку карты.</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="140"/>
        <source>Nearest camera first; click to open:</source>
        <translation>Ближайшая камера первой; щёлкните, чтобы открыть:</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="91"/>
        <source>The clicked points and their measurement</source>
        <translation>Указанные точки и результат их измерения</translation>
    </message>
    <message>
        <location filename="../gui/results_panel.py" line="108"/>
        <source>The photos that see the map point</source>
        <translation>Снимки, которые видят точку карты</translation>
    </message>
</context>
<context>
    <name>SetupPanel</name>
    <message>
        <location filename="../gui/setup_panel.py" line="19"/>
        <source>Calibration</source>
        <translation>Калибровка</translation>
    </message>
    <message>
        <location filename="../gui/setup_panel.py" line="21"/>
        <source>Ground</source>
        <translation>Местность</translation>
    </message>
</context>
<context>
    <name>core</name>
    <message>
        <location filename="../adapter/destinations.py" line="64"/>
        <source>{0}: the folder of {1} does not exist</source>
        <translation>{0}: папка для {1} не существует</translation>
    </message>
    <message>
        <location filename="../adapter/destinations.py" line="73"/>
        <source>{0} ({1}) is also the input {2} ({3}): writing it would destroy the input; choose another output</source>
        <translation>{0} ({1}) совпадает с входными данными {2} ({3}): запись уничтожила бы их; выберите другой результат</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="35"/>
        <source>None of the photos has a GPS position.</source>
        <translation>Ни у одного снимка нет GPS-координат.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="70"/>
        <source>GDAL cannot decode the image</source>
        <translation>GDAL не может декодировать изображение</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="78"/>
        <source>No DEM layer given.</source>
        <translation>Не указан слой ЦМР.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="82"/>
        <source>Cannot open the DEM {0}.</source>
        <translation>Не удаётся открыть ЦМР {0}.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="92"/>
        <source>Cannot warp the DEM {0} to EPSG:{1}.</source>
        <translation>Не удаётся перепроецировать ЦМР {0} в EPSG:{1}.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="96"/>
        <source>The DEM {0} is not north-up.</source>
        <translation>ЦМР {0} не ориентирована на север.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="100"/>
        <source>Cannot read the DEM {0}.</source>
        <translation>Не удаётся прочитать ЦМР {0}.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="107"/>
        <source>The DEM {0} has no data.</source>
        <translation>В ЦМР {0} нет данных.</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="61"/>
        <source>The {0} layer has no CRS: set one so its coordinates can be used.</source>
        <translation>У слоя «{0}» не задана система координат: задайте её, чтобы можно было использовать координаты.</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="66"/>
        <source>The {0} layer has no field &apos;{1}&apos;.</source>
        <translation>В слое «{0}» нет поля «{1}».</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="70"/>
        <source>The {0} layer must hold polygons (footprints) or points (control points).</source>
        <translation>Слой «{0}» должен содержать полигоны (контуры) или точки (опорные точки).</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="91"/>
        <source>The {0} layer has no features.</source>
        <translation>В слое «{0}» нет объектов.</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="119"/>
        <source>{0} feature {1} names no photo</source>
        <translation>{0}, объект {1}: снимок не указан</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="124"/>
        <source>{0}: no such photo in {1}</source>
        <translation>{0}: такого снимка нет в {1}</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="128"/>
        <source>{0} has no geometry</source>
        <translation>У {0} нет геометрии</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="132"/>
        <source>{0} has {1} corners: a footprint polygon needs exactly 4 (the image corners)</source>
        <translation>У {0} углов: {1}, а полигону контура нужно ровно 4 (углы кадра)</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="137"/>
        <source>{0}: a control point needs numeric col and row fields</source>
        <translation>{0}: у опорной точки должны быть числовые поля col и row</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="160"/>
        <source>{0} has vertices its layer&apos;s CRS cannot transform (outside the CRS&apos;s area): check the layer&apos;s CRS</source>
        <translation>У {0} есть вершины, которые система координат слоя не может пересчитать (вне области действия СК): проверьте СК слоя</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="169"/>
        <source>{0:d} {1} features cannot be used: {2}</source>
        <translation>Объекты «{1}», которые нельзя использовать: {0:d} — {2}</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="182"/>
        <source>{0}: the paper method takes one footprint per photo</source>
        <translation>{0}: метод статьи принимает один контур на снимок</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="525"/>
        <source>The DEM ground needs a DEM layer.</source>
        <translation>Для местности по ЦМР нужен слой ЦМР.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="527"/>
        <source>A DEM layer is required.</source>
        <translation>Требуется слой ЦМР.</translation>
    </message>
    <message>
        <location filename="../algorithms/base.py" line="537"/>
        <source>The take-off height is unknown: give TAKEOFF_Z or a DEM.</source>
        <translation>Высота точки взлёта неизвестна: укажите TAKEOFF_Z или ЦМР.</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="174"/>
        <source>Paper calibration failed: {0}</source>
        <translation>Калибровка по методу статьи не удалась: {0}</translation>
    </message>
    <message>
        <location filename="../algorithms/calibrate.py" line="182"/>
        <source>Calibration failed: {0}</source>
        <translation>Калибровка не удалась: {0}</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="82"/>
        <source>its footprint misses the ground</source>
        <translation>его контур не встречает местность</translation>
    </message>
    <message>
        <location filename="../algorithms/footprints.py" line="87"/>
        <source>its footprint has no finite coordinates in the output CRS</source>
        <translation>у его контура нет конечных координат в системе координат результата</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="125"/>
        <source>the image centre does not see the ground (no own GSD); give GSD</source>
        <translation>центр кадра не видит местность (нет собственного размера пикселя на местности); укажите GSD</translation>
    </message>
    <message>
        <location filename="../algorithms/georeference.py" line="170"/>
        <source>cannot write {0}</source>
        <translation>не удаётся записать {0}</translation>
    </message>
    <message>
        <location filename="../core/calibration_run.py" line="69"/>
        <source>{0} lies (partly) outside the DEM or on no-data.</source>
        <translation>{0} (частично) вне ЦМР или в области без данных.</translation>
    </message>
    <message>
        <location filename="../core/calibration_run.py" line="73"/>
        <source>{0}: no height — no DEM, no z, and the photo has no relative altitude.</source>
        <translation>{0}: нет высоты — нет ни ЦМР, ни z, а у снимка нет относительной высоты.</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="377"/>
        <source>{0}: {1}</source>
        <translation>{0}: {1}</translation>
    </message>
    <message>
        <location filename="../core/georeference.py" line="63"/>
        <source>the cell size must be a positive number of metres, not {0!r}</source>
        <translation>размер ячейки должен быть положительным числом метров, а не {0!r}</translation>
    </message>
    <message>
        <location filename="../core/georeference.py" line="67"/>
        <source>the footprint is not finite</source>
        <translation>контур снимка не конечен</translation>
    </message>
    <message>
        <location filename="../core/georeference.py" line="83"/>
        <source>{0:d} × {1:d} cells of {2:.3g} m: the cell size is too small for this footprint</source>
        <translation>{0:d} × {1:d} ячеек по {2:.3g} м: размер ячейки слишком мал для этого контура</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="137"/>
        <source>{0}: refusing to write a non-finite number</source>
        <translation>{0}: нечисловое или бесконечное значение не записывается</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="161"/>
        <source>{0}: not a calibration file (not UTF-8 text)</source>
        <translation>{0}: не файл калибровки (не текст UTF-8)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="327"/>
        <source>{0}: not a valid calibration file (nested deeper than {1:d} levels)</source>
        <translation>{0}: недопустимый файл калибровки (вложенность глубже {1:d} уровней)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="173"/>
        <source>{0}: not a valid calibration file ({1})</source>
        <translation>{0}: недопустимый файл калибровки ({1})</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="204"/>
        <source>{0}: cannot read the calibration file ({1})</source>
        <translation>{0}: не удаётся прочитать файл калибровки ({1})</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="191"/>
        <source>{0}: not a calibration file (not a regular file)</source>
        <translation>{0}: не файл калибровки (не обычный файл)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="210"/>
        <source>{0}: too large to be a calibration file</source>
        <translation>{0}: слишком велик для файла калибровки</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="281"/>
        <source>{0}: not a DirectGeo calibration file (no &quot;format&quot;: &quot;{1}&quot;)</source>
        <translation>{0}: не файл калибровки DirectGeo (нет &quot;format&quot;: &quot;{1}&quot;)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="285"/>
        <source>{0}: invalid version {1}</source>
        <translation>{0}: недопустимая версия {1}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="287"/>
        <source>{0}: written by a newer DirectGeo (file version {1}, this version reads up to {2:d}); update the plugin</source>
        <translation>{0}: записан более новой версией DirectGeo (версия файла {1}, эта версия читает до {2:d}); обновите модуль</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="292"/>
        <source>{0}: unknown method {1} (expected one of {2})</source>
        <translation>{0}: неизвестный метод {1} (ожидается один из {2})</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="297"/>
        <source>{0}: the {1} calibration lacks {2}</source>
        <translation>{0}: в калибровке {1} нет {2}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="308"/>
        <source>{0}: {1} must be a list of objects</source>
        <translation>{0}: {1} должно быть списком объектов</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="322"/>
        <source>{0}: not a valid calibration file ({1} is not a finite number)</source>
        <translation>{0}: недопустимый файл калибровки ({1} — не конечное число)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="339"/>
        <source>{0}: no camera description</source>
        <translation>{0}: нет описания камеры</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="343"/>
        <source>{0}: camera {1} must be a positive integer (at most {2:d})</source>
        <translation>{0}: camera {1} должно быть положительным целым (не больше {2:d})</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="348"/>
        <source>{0}: {1} must be a string or null</source>
        <translation>{0}: {1} должно быть строкой или null</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="470"/>
        <source>{0}: {1} must be an object</source>
        <translation>{0}: {1} должно быть объектом</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="359"/>
        <source>{0}: {1} must be a list of three 1 or -1</source>
        <translation>{0}: {1} должно быть списком из трёх чисел 1 или -1</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="364"/>
        <source>{0}: {1} must be a permutation of 0, 1, 2</source>
        <translation>{0}: {1} должно быть перестановкой 0, 1, 2</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="378"/>
        <source>{0}: {1} must be an integer from 0 to {2:d}, not {3}</source>
        <translation>{0}: {1} должно быть целым от 0 до {2:d}, а не {3}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="382"/>
        <source>{0}: {1} must be one of {2}, not {3}</source>
        <translation>{0}: {1} должно быть одним из {2}, а не {3}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="393"/>
        <source>{0}: {1} must be null or two positive integers (at most {2:d})</source>
        <translation>{0}: {1} должно быть null или двумя положительными целыми (не больше {2:d})</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="492"/>
        <source>{0}: {1} must be a finite number, not {2}</source>
        <translation>{0}: {1} должно быть конечным числом, а не {2}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="495"/>
        <source>{0}: {1} must be between {2:g} and {3:g}, not {4}</source>
        <translation>{0}: {1} должно быть от {2:g} до {3:g}, а не {4}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="504"/>
        <source>{0}: {1} must be a list of {2:d} numbers</source>
        <translation>{0}: {1} должно быть списком из {2:d} чисел</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="554"/>
        <source>{0}: {1} must be a string</source>
        <translation>{0}: {1} должно быть строкой</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="555"/>
        <source>{0}: {1} must be a list of strings</source>
        <translation>{0}: {1} должно быть списком строк</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="556"/>
        <source>{0}: {1} must be a number or null</source>
        <translation>{0}: {1} должно быть числом или null</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="557"/>
        <source>{0}: {1} must be a list of numbers</source>
        <translation>{0}: {1} должно быть списком чисел</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="558"/>
        <source>{0}: {1} must be an object of numbers</source>
        <translation>{0}: {1} должно быть объектом из чисел</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="559"/>
        <source>{0}: {1} must be a list of lists of numbers</source>
        <translation>{0}: {1} должно быть списком списков чисел</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="560"/>
        <source>{0}: {1} must be null, an integer or a list of integers</source>
        <translation>{0}: {1} должно быть null, целым числом или списком целых</translation>
    </message>
    <message>
        <location filename="../core/io/files.py" line="39"/>
        <source>Cannot write {0}: {1}</source>
        <translation>Не удаётся записать {0}: {1}</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="97"/>
        <source>not a regular file</source>
        <translation>не обычный файл</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="140"/>
        <source>empty file</source>
        <translation>пустой файл</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="141"/>
        <source>file is too short to be a JPEG</source>
        <translation>файл слишком короткий для JPEG</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="144"/>
        <source>not a JPEG file ({0})</source>
        <translation>не файл JPEG ({0})</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="225"/>
        <source>truncated JPEG: the file ends before the image data</source>
        <translation>обрезанный JPEG: файл заканчивается до данных изображения</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="154"/>
        <source>corrupt JPEG: expected a marker, found byte 0x{0:02X}</source>
        <translation>повреждённый JPEG: ожидался маркер, найден байт 0x{0:02X}</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="162"/>
        <source>JPEG has no image data (end of image before the first scan)</source>
        <translation>в JPEG нет данных изображения (конец изображения до первого скана)</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="165"/>
        <source>truncated JPEG: the file ends inside a segment header</source>
        <translation>обрезанный JPEG: файл заканчивается внутри заголовка сегмента</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="169"/>
        <source>corrupt JPEG: segment FF{0:02X} has an impossible length {1:d}</source>
        <translation>повреждённый JPEG: у сегмента FF{0:02X} невозможная длина {1:d}</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="174"/>
        <source>truncated JPEG: segment FF{0:02X} of {1:d} bytes runs past the end of the file</source>
        <translation>обрезанный JPEG: сегмент FF{0:02X} длиной {1:d} байт выходит за конец файла</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="222"/>
        <source>JPEG header is larger than {0:d} bytes</source>
        <translation>заголовок JPEG больше {0:d} байт</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="187"/>
        <source>truncated JPEG: the file ends inside segment FF{0:02X}</source>
        <translation>обрезанный JPEG: файл заканчивается внутри сегмента FF{0:02X}</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="192"/>
        <source>corrupt JPEG: frame header too short</source>
        <translation>повреждённый JPEG: слишком короткий заголовок кадра</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="205"/>
        <source>corrupt JPEG: more than {0:d} segments before the image data</source>
        <translation>повреждённый JPEG: больше {0:d} сегментов до данных изображения</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="233"/>
        <source>looks like PNG</source>
        <translation>похоже на PNG</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="235"/>
        <source>looks like TIFF</source>
        <translation>похоже на TIFF</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="237"/>
        <source>looks like an ISO media file (video or HEIF)</source>
        <translation>похоже на медиафайл ISO (видео или HEIF)</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="240"/>
        <source>looks like RIFF (AVI/WebP)</source>
        <translation>похоже на RIFF (AVI/WebP)</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="242"/>
        <source>looks like GIF</source>
        <translation>похоже на GIF</translation>
    </message>
    <message>
        <location filename="../core/io/jpeg.py" line="243"/>
        <source>starts with bytes {0}</source>
        <translation>начинается с байтов {0}</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="161"/>
        <source>cannot read the file ({0})</source>
        <translation>не удаётся прочитать файл ({0})</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="294"/>
        <source>the frame is {0} × {1} pixels but the metadata describes {2} × {3}: a rotated copy (which way it was turned cannot be known); use the original photo</source>
        <translation>кадр {0} × {1} пикселей, а метаданные описывают {2} × {3}: это повёрнутая копия (в какую сторону её повернули, узнать нельзя); используйте исходный снимок</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="355"/>
        <source>{0} {1:g}° is outside what a drone can report (±{2:g}°): a corrupt field</source>
        <translation>{0} {1:g}° вне диапазона, который может сообщить БПЛА (±{2:g}°): повреждённое поле</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="362"/>
        <source>gimbal yaw</source>
        <translation>рыскание подвеса</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="363"/>
        <source>gimbal pitch</source>
        <translation>тангаж подвеса</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="364"/>
        <source>gimbal roll</source>
        <translation>крен подвеса</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="365"/>
        <source>flight yaw</source>
        <translation>рыскание аппарата</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="366"/>
        <source>flight pitch</source>
        <translation>тангаж аппарата</translation>
    </message>
    <message>
        <location filename="../core/io/metadata.py" line="367"/>
        <source>flight roll</source>
        <translation>крен аппарата</translation>
    </message>
    <message>
        <location filename="../core/io/photos.py" line="43"/>
        <source>no such photo or folder: {0}</source>
        <translation>нет такого снимка или папки: {0}</translation>
    </message>
    <message>
        <location filename="../core/io/photos.py" line="58"/>
        <source>cannot read the folder {0} ({1})</source>
        <translation>не удаётся прочитать папку {0} ({1})</translation>
    </message>
    <message>
        <location filename="../core/io/photos.py" line="60"/>
        <source>cannot read the folder ({0})</source>
        <translation>не удаётся прочитать папку ({0})</translation>
    </message>
    <message>
        <location filename="../core/io/photos.py" line="65"/>
        <source>a link to a folder already searched (not searched again)</source>
        <translation>ссылка на уже просмотренную папку (повторно не просматривается)</translation>
    </message>
    <message>
        <location filename="../core/io/xmp.py" line="83"/>
        <source>malformed XMP packet: {0}</source>
        <translation>некорректный пакет XMP: {0}</translation>
    </message>
    <message>
        <location filename="../core/io/xmp.py" line="100"/>
        <source>XMP packet declares a document type (entities are refused)</source>
        <translation>пакет XMP объявляет тип документа (сущности не принимаются)</translation>
    </message>
    <message>
        <location filename="../core/io/xmp.py" line="104"/>
        <source>XMP packet refers to an external entity</source>
        <translation>пакет XMP ссылается на внешнюю сущность</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="97"/>
        <source>KNOWN=DEM needs a DEM</source>
        <translation>для KNOWN=DEM нужна ЦМР</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="100"/>
        <source>a fixed X, Y or Z needs a finite VALUE</source>
        <translation>для заданной X, Y или Z нужно конечное значение VALUE</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="113"/>
        <source>no relative altitude in the metadata (the absolute altitude was read): the take-off ground plane (absolute − relative altitude) is unknown; give a DEM or a fixed ground height (KNOWN=Z with VALUE)</source>
        <translation>в метаданных нет относительной высоты (абсолютная прочитана): плоскость земли в точке взлёта (абсолютная − относительная высота) неизвестна; укажите ЦМР или заданную высоту местности (KNOWN=Z и VALUE)</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="118"/>
        <source>no absolute altitude in the metadata (the relative altitude was read): give the take-off ground height (TAKEOFF_Z with ALTITUDE = take-off + relative altitude) or a DEM</source>
        <translation>в метаданных нет абсолютной высоты (относительная прочитана): укажите высоту земли в точке взлёта (TAKEOFF_Z при ALTITUDE = точка взлёта + относительная высота) или ЦМР</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="123"/>
        <source>no usable absolute altitude (the EXIF altitude {0} m is not a camera height) and no relative altitude: the camera height is unknown; give the flying height above the take-off ground (FLYING_HEIGHT) with the take-off height (TAKEOFF_Z and ALTITUDE = take-off + relative altitude) or a DEM</source>
        <translation>нет пригодной абсолютной высоты (высота EXIF {0} м — не высота камеры) и нет относительной высоты: высота камеры неизвестна; укажите высоту полёта над землёй в точке взлёта (FLYING_HEIGHT) вместе с высотой точки взлёта (TAKEOFF_Z и ALTITUDE = точка взлёта + относительная высота) или ЦМР</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="128"/>
        <source>no absolute and no relative altitude in the metadata: the camera height is unknown; give the flying height above the take-off ground (FLYING_HEIGHT) with the take-off height (TAKEOFF_Z and ALTITUDE = take-off + relative altitude) or a DEM</source>
        <translation>в метаданных нет ни абсолютной, ни относительной высоты: высота камеры неизвестна; укажите высоту полёта над землёй в точке взлёта (FLYING_HEIGHT) вместе с высотой точки взлёта (TAKEOFF_Z и ALTITUDE = точка взлёта + относительная высота) или ЦМР</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="219"/>
        <source>missing {0} (needed by the paper method)</source>
        <translation>нет {0} (нужно для метода статьи)</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="354"/>
        <source>invalid paper view {0!r}</source>
        <translation>недопустимый вид метода статьи {0!r}</translation>
    </message>
    <message>
        <location filename="../core/mapping.py" line="368"/>
        <source>invalid field of view {0}={1!r}</source>
        <translation>недопустимый угол обзора {0}={1!r}</translation>
    </message>
    <message>
        <location filename="../core/paper/basis.py" line="182"/>
        <source>{0}: missing {1} (needed by the paper method)</source>
        <translation>{0}: нет {1} (нужно для метода статьи)</translation>
    </message>
    <message>
        <location filename="../core/paper/calibration.py" line="46"/>
        <source>unknown corner convention {0!r}</source>
        <translation>неизвестное соглашение об углах {0!r}</translation>
    </message>
    <message>
        <location filename="../core/paper/calibration.py" line="120"/>
        <source>a reference polygon needs exactly 4 vertices</source>
        <translation>у эталонного полигона должно быть ровно 4 вершины</translation>
    </message>
    <message>
        <location filename="../core/paper/calibration.py" line="159"/>
        <source>view {0} does not survive the training samples (steps III–IV)</source>
        <translation>вид {0} не проходит отбор по обучающим образцам (шаги III–IV)</translation>
    </message>
    <message>
        <location filename="../core/paper/calibration.py" line="172"/>
        <source>the training photos have different 35 mm focal lengths: the paper method calibrates one camera at a time</source>
        <translation>у обучающих снимков разные фокусные расстояния в полнокадровом эквиваленте: метод статьи калибрует по одной камере</translation>
    </message>
    <message>
        <location filename="../core/paper/calibration.py" line="216"/>
        <source>no view survives the training samples (steps III–IV)</source>
        <translation>ни один вид не проходит отбор по обучающим образцам (шаги III–IV)</translation>
    </message>
    <message>
        <location filename="../core/paper/views.py" line="219"/>
        <source>need one reference polygon per training sample (got {0:d} and {1:d})</source>
        <translation>нужен один эталонный полигон на обучающий образец (получено {0:d} и {1:d})</translation>
    </message>
    <message>
        <location filename="../core/paper/views.py" line="265"/>
        <source>cannot read the view {0!r} (expected d=(…) s=(…) c=(…))</source>
        <translation>не удаётся прочитать вид {0!r} (ожидается d=(…) s=(…) c=(…))</translation>
    </message>
    <message>
        <location filename="../core/paper/views.py" line="272"/>
        <source>cannot read the view {0!r}</source>
        <translation>не удаётся прочитать вид {0!r}</translation>
    </message>
    <message>
        <location filename="../core/paper/views.py" line="275"/>
        <source>the view {0!r} needs three offsets, three signs ±1 and an order of 0, 1, 2</source>
        <translation>для вида {0!r} нужны три смещения, три знака ±1 и порядок из 0, 1, 2</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="216"/>
        <source>invalid rigorous parameters (mounting index {0:d})</source>
        <translation>недопустимые параметры строгого метода (номер варианта установки {0:d})</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="220"/>
        <source>invalid rigorous parameters (yaw source {0!r})</source>
        <translation>недопустимые параметры строгого метода (источник рыскания {0!r})</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="235"/>
        <source>invalid rigorous parameters (wrong vector length)</source>
        <translation>недопустимые параметры строгого метода (неверная длина вектора)</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="239"/>
        <source>invalid rigorous parameters (non-finite or impossible value)</source>
        <translation>недопустимые параметры строгого метода (не конечное или невозможное значение)</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="246"/>
        <source>invalid rigorous parameters ({0})</source>
        <translation>недопустимые параметры строгого метода ({0})</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="309"/>
        <source>{0}: a reference footprint needs exactly 4 corners, not {1:d}</source>
        <translation>{0}: у эталонного полигона должно быть ровно 4 угла, а не {1:d}</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="316"/>
        <source>unknown corner order {0!r}</source>
        <translation>неизвестный порядок углов {0!r}</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="348"/>
        <source>the references give equations that cannot be solved ({0}): check that each lies on the photo it names and that they spread over the photos</source>
        <translation>эталоны дают нерешаемую систему уравнений ({0}): проверьте, что каждый лежит на указанном в нём снимке и что они распределены по снимкам</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="359"/>
        <source>no reference observations</source>
        <translation>нет эталонных измерений</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="362"/>
        <source>references on one photo only ({0}): the camera&apos;s errors cannot be told from that photo&apos;s own attitude and position errors; add references on more photos (best several, on both flight directions)</source>
        <translation>эталоны только на одном снимке ({0}): ошибки камеры невозможно отличить от ошибок ориентации и положения самого снимка; добавьте эталоны на другие снимки (лучше несколько, в обоих направлениях полёта)</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="380"/>
        <source>no reference photo has the metadata a camera model needs</source>
        <translation>ни у одного эталонного снимка нет метаданных, нужных для модели камеры</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="903"/>
        <source>cancelled</source>
        <translation>отменено</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="468"/>
        <source>under the calibration no reference point&apos;s pixel reaches the ground: check that the DEM covers the references</source>
        <translation>с этой калибровкой ни один пиксель эталонных точек не достигает местности: проверьте, что ЦМР покрывает эталоны</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="588"/>
        <source>all {0:d} reference points lie within {1:.1f} m of one place, {2:.0f} m from the cameras: they cannot determine a camera; spread them over the photos</source>
        <translation>все {0:d} эталонные точки лежат в пределах {1:.1f} м от одного места, в {2:.0f} м от камер: по ним камеру не определить; распределите их по снимкам</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="593"/>
        <source>all {0:d} reference points lie on one line ({1:.1f} m wide over {2:.0f} m): a rotation about it cannot be told from a shift across it; add points off the line</source>
        <translation>все {0:d} эталонные точки лежат на одной линии (ширина {1:.1f} м на длине {2:.0f} м): поворот вокруг неё не отличить от сдвига поперёк; добавьте точки вне линии</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="612"/>
        <source>{0} lies {1:.0f} m above photo {2}&apos;s camera, out of its view</source>
        <translation>{0} на {1:.0f} м выше камеры снимка {2}, вне её поля зрения</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="616"/>
        <source>{0}: check the heights (the DEM&apos;s, or the points&apos; z) and that they are in the photos&apos; vertical reference</source>
        <translation>{0}: проверьте высоты (ЦМР или z точек) и то, что они в той же системе высот, что и у снимков</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="648"/>
        <source>{0} lies {1:.0f} m outside photo {2}&apos;s footprint (its metadata can be off by {3:.0f} m there)</source>
        <translation>{0} в {1:.0f} м за контуром снимка {2} (его метаданные могут ошибаться там на {3:.0f} м)</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="653"/>
        <source>{0}: more than the metadata can be off; check the layer&apos;s CRS and the photo names (or the photos&apos; positions and yaws)</source>
        <translation>{0}: больше, чем могут ошибаться метаданные; проверьте систему координат слоя и имена снимков (или положения и углы рыскания снимков)</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="665"/>
        <source>the control points of photo {0} fit no camera: RMS {1:.0f} px with its position, attitude and focal length free (the worst, {2}, {3:.0f} px)</source>
        <translation>опорные точки снимка {0} не согласуются ни с какой камерой: СКО {1:.0f} пкс при свободных положении, ориентации и фокусном расстоянии (худшая, {2}, — {3:.0f} пкс)</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="671"/>
        <source>{0}: check their col and row (pixels right and down from the top-left corner) and their coordinates</source>
        <translation>{0}: проверьте их col и row (пиксели вправо и вниз от верхнего левого угла) и их координаты</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="695"/>
        <source>{0}; {1}</source>
        <translation>{0}; {1}</translation>
    </message>
    <message>
        <location filename="../core/rigorous/calibration.py" line="757"/>
        <source>the references of photo {0} disagree with the other photos&apos; far more than the photos&apos; own errors allow ({1:.0f} times what they explain, the others {2:.1f} times), and too few reference photos are left to tell which are wrong: check its yaw, position and references, or add reference photos</source>
        <translation>эталоны снимка {0} расходятся с эталонами других снимков намного сильнее, чем допускают собственные ошибки снимков (в {1:.0f} раз больше объяснимого, у остальных — в {2:.1f} раза), а эталонных снимков осталось слишком мало, чтобы понять, какие ошибочны: проверьте его угол рыскания, положение и эталоны или добавьте эталонные снимки</translation>
    </message>
    <message>
        <location filename="../core/rigorous/projection.py" line="92"/>
        <source>no {0} in the metadata</source>
        <translation>в метаданных нет {0}</translation>
    </message>
    <message>
        <location filename="../gui/session.py" line="136"/>
        <source>no GPS position in the metadata</source>
        <translation>в метаданных нет GPS-координат</translation>
    </message>
    <message>
        <location filename="../core/rigorous/projection.py" line="110"/>
        <source>no absolute altitude in the metadata</source>
        <translation>в метаданных нет абсолютной высоты</translation>
    </message>
    <message>
        <location filename="../core/rigorous/projection.py" line="114"/>
        <source>no relative altitude in the metadata</source>
        <translation>в метаданных нет относительной высоты</translation>
    </message>
    <message>
        <location filename="../core/rigorous/projection.py" line="119"/>
        <source>no focal length or image size in the metadata</source>
        <translation>в метаданных нет фокусного расстояния или размера изображения</translation>
    </message>
    <message>
        <location filename="../gui/control_points.py" line="86"/>
        <source>{0} exists already: choose a new file.</source>
        <translation>{0} уже существует: выберите новый файл.</translation>
    </message>
    <message>
        <location filename="../gui/points_layer.py" line="162"/>
        <source>Cannot create {0}: {1}</source>
        <translation>Не удаётся создать {0}: {1}</translation>
    </message>
    <message>
        <location filename="../gui/points_layer.py" line="140"/>
        <source>Cannot open {0}.</source>
        <translation>Не удаётся открыть {0}.</translation>
    </message>
    <message>
        <location filename="../gui/points_layer.py" line="79"/>
        <source>No points to save.</source>
        <translation>Нет точек для сохранения.</translation>
    </message>
    <message>
        <location filename="../gui/points_layer.py" line="84"/>
        <source>{0} lacks the field(s) {1}.</source>
        <translation>В {0} нет полей: {1}.</translation>
    </message>
    <message>
        <location filename="../gui/points_layer.py" line="106"/>
        <source>Cannot write to {0}: {1}</source>
        <translation>Не удаётся записать в {0}: {1}</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="417"/>
        <source>{0}: {1} must be a list of distinct parameter names</source>
        <translation>{0}: {1} должно быть списком различных имён параметров</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="421"/>
        <source>{0}: {1} must name the fitted parameters (free) in their order</source>
        <translation>{0}: {1} должно перечислять уточняемые (свободные) параметры по порядку</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="429"/>
        <source>{0}: {1} must be {2:d} rows of {2:d} numbers (one per fitted parameter)</source>
        <translation>{0}: {1} должно быть {2:d} строками по {2:d} чисел (по одному на уточняемый параметр)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="436"/>
        <source>{0}: {1} must be symmetric</source>
        <translation>{0}: {1} должна быть симметричной</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="440"/>
        <source>{0}: {1} must be positive semi-definite (a covariance)</source>
        <translation>{0}: {1} должна быть положительно полуопределённой (ковариационной)</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="447"/>
        <source>{0}: {1} must be an object of parameter names</source>
        <translation>{0}: {1} должно быть объектом с именами параметров</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="474"/>
        <source>{0}: {1} must be a list of distinct parameter names, none fitted</source>
        <translation>{0}: {1} должно быть списком различных имён параметров, ни один из которых не уточняется</translation>
    </message>
    <message>
        <location filename="../core/io/calibration_file.py" line="480"/>
        <source>{0}: {1} must be {2:d} rows (one per fitted parameter) of {3:d} numbers (one per held parameter)</source>
        <translation>{0}: {1} должно быть {2:d} строками (по одной на уточняемый параметр) по {3:d} чисел (по одному на фиксированный параметр)</translation>
    </message>
</context>
<context>
    <name>messages</name>
    <message>
        <location filename="../adapter/messages.py" line="45"/>
        <source>internal error: please report (details in the DirectGeo message log)</source>
        <translation>внутренняя ошибка: пожалуйста, сообщите о ней (подробности в журнале сообщений DirectGeo)</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="110"/>
        <source>{0} feature {1} (photo &apos;{2}&apos;)</source>
        <translation>{0}, объект {1} (снимок «{2}»)</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="282"/>
        <source>reference</source>
        <translation>эталон</translation>
    </message>
    <message>
        <location filename="../adapter/references.py" line="235"/>
        <source>{0}: drawn as {1}, but its vertices fit the photo&apos;s metadata footprint better in another order; check the polygon.</source>
        <translation>{0}: оцифрован как {1}, но его вершины лучше соответствуют контуру снимка по метаданным в другом порядке; проверьте полигон.</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="86"/>
        <source>Warping the DEM to {0}</source>
        <translation>Перепроецирование ЦМР в {0}</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="123"/>
        <source>… and {0} more photos from another camera</source>
        <translation>… и ещё снимков с другой камеры: {0}</translation>
    </message>
    <message>
        <location filename="../adapter/qgis_io.py" line="140"/>
        <source>Feature {0} has no geometry; skipped</source>
        <translation>У объекта {0} нет геометрии; пропущен</translation>
    </message>
</context>
</TS>
