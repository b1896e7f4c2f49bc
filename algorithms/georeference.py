"""directgeo:georeference — each photo as a GeoTIFF on the ground."""

import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
)

from ..adapter import destinations, qgis_io
from ..core import georeference, mapping
from ..core.errors import QT_TRANSLATE_NOOP, GroundError, OutputError
from ..core.geometry import terrain
from ..core.io import photos
from .base import MappingAlgorithm

# Rows per block: a row of tiles, and a multiple of the coarsest overview's
# factor (32), so each block's overviews are whole rows of theirs.  Each
# block is flushed once written: GDAL compresses its tiles (on its threads)
# while the next blocks are computed, not all at the end, and its cache
# stays small.
BLOCK_ROWS = 512
TILE_ROWS = 512  # BLOCKYSIZE
# DEFLATE at level 1 with the horizontal predictor: 5× faster to write than
# the default level 6, files about 10 % larger (libdeflate); 512-pixel tiles
# (as orthority writes): a quarter fewer seconds compressing than 256.
CREATE_OPTIONS = ["TILED=YES", "COMPRESS=DEFLATE", "PREDICTOR=2", "ZLEVEL=1",
                  "BIGTIFF=IF_SAFER", "BLOCKXSIZE=512", "BLOCKYSIZE=512", "NUM_THREADS=ALL_CPUS"]
# Overviews halve the grid while its smaller side keeps this many cells,
# down to the coarsest factor 32 (orthority stops at 256 cells: one level
# less here, a thousandth of the cells; a small photo keeps its overviews).
OVERVIEW_MIN_CELLS = 64
OVERVIEW_FACTORS = (2, 4, 8, 16, 32)
# Points per image edge of the outline that bounds, on a DEM, where cells
# can have ground (``georeference.seen_extent``).
SEEN_PER_EDGE = 32
# Threads computing blocks of rows (numpy releases the GIL); the process
# stays one (inside qgis_process sys.executable is not a Python).
THREADS = max(min(os.cpu_count() or 1, 4), 1)


class GeoreferenceAlgorithm(MappingAlgorithm):
    GSD = "GSD"
    MASK_HIDDEN = "MASK_HIDDEN"
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    NAME = "georeference"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("GeoreferenceAlgorithm", "Georeferenced photos")
    GROUP = QT_TRANSLATE_NOOP("GeoreferenceAlgorithm", "Mapping")
    GROUP_ID = "mapping"
    ICON = "georeference.svg"
    HELP = QT_TRANSLATE_NOOP("GeoreferenceAlgorithm",
                             "Each photo as a GeoTIFF on the ground, in the photos' UTM zone, "
                             "north up: every cell of the output is mapped back into the photo "
                             "(ground to pixel, lens included, height from the DEM or the metadata "
                             "ground plane) and sampled bilinearly, so the photo lies in place "
                             "under its footprint. Cells the photo does not see are transparent "
                             "(alpha band), and so, on a DEM, is ground hidden from the camera "
                             "behind higher ground (rigorous method). Tiled, DEFLATE-compressed, "
                             "with overviews; one file <photo name>.tif per photo (photos whose "
                             "names differ only by the extension or folder get the extension or "
                             "folder in their file name).")

    def initAlgorithm(self, config=None):
        self.add_photo_parameters(target_crs=False)
        self.add(QgsProcessingParameterNumber(
            self.GSD, self.tr("Cell size (m, 0 = the photo's own)"),
            type=QgsProcessingParameterNumber.Type.Double, minValue=0.0, defaultValue=0.0),
            self.tr("Ground size of the output cells in metres; 0 uses each photo's ground sample "
                    "distance at its centre."))
        self.add(QgsProcessingParameterBoolean(
            self.MASK_HIDDEN, self.tr("Leave out ground hidden behind the DEM"),
            defaultValue=True),
            self.tr("With a DEM, cells whose ground the camera cannot see because "
                    "higher ground lies in front of it (behind a hill, in an "
                    "oblique photo) are transparent. Off, they show what hides "
                    "them: a second copy of the hill. The paper method's line "
                    "model knows no hiding."), advanced=True)
        self.add_max_range(mapping.DEFAULT_FOOTPRINT_RANGE_M,
                           self.tr("Ground farther from the camera than this (oblique photos) is "
                                   "left out."))
        self.add(QgsProcessingParameterFolderDestination(
            self.OUTPUT, self.tr("Output folder")),
            self.tr("Folder for the GeoTIFFs (created if needed)."))
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("GeoTIFFs written")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Photos skipped")))

    def process(self, parameters, context, feedback):
        setup = self.mapping_setup(parameters, context, feedback)
        gsd = self.parameterAsDouble(parameters, self.GSD, context)
        max_range = self.parameterAsDouble(parameters, self.MAX_RANGE, context)
        mask_hidden = self.parameterAsBoolean(parameters, self.MASK_HIDDEN, context)
        folder = self.parameterAsString(parameters, self.OUTPUT, context)
        os.makedirs(folder, exist_ok=True)
        # One GeoTIFF per photo, named by its stem (unique even for X.JPG
        # beside X.jpeg); none of them may be an input (a DEM of that name).
        targets = {path: os.path.join(folder, name) for path, name in
                   photos.output_names([m.path for m in setup.metas], ".tif").items()}
        destinations.refuse_overwriting(
            self.input_places(parameters, context),
            [destinations.Place(self.OUTPUT, t, None) for t in targets.values()])
        written = []
        span = 90.0 / max(len(setup.metas), 1)

        def write(meta, mapper):
            start = feedback.progress()  # where map_photos put this photo
            path = self._one(meta, mapper, setup, gsd, max_range, mask_hidden,
                             targets[meta.path], feedback, start, span)
            written.append(path)
            if context.project() is not None:
                details = QgsProcessingContext.LayerDetails(
                    os.path.splitext(os.path.basename(path))[0], context.project(), self.OUTPUT)
                context.addLayerToLoadOnCompletion(path, details)

        skipped = self.skipped + self.map_photos(setup, feedback, write)
        feedback.pushInfo(self.tr("{0} GeoTIFFs written to {1}, {2} photos skipped").format(
            len(written), folder, skipped))
        return {self.OUTPUT: folder, self.COUNT: len(written), self.SKIPPED: skipped}

    def _one(self, meta, mapper, setup, gsd, max_range, mask_hidden, target, feedback, start,
             span):
        surface = mapper.surface
        vertices, _ = mapper.footprint(max_range)
        cell = gsd if gsd > 0 else mapper.gsd_m()
        if not math.isfinite(cell):
            raise GroundError(QT_TRANSLATE_NOOP(
                "core", "the image centre does not see the ground (no own GSD); give GSD"))
        within = None
        if isinstance(surface, terrain.Dem):
            outline, _ = mapper.footprint(max_range, per_edge=SEEN_PER_EDGE)
            within = georeference.seen_extent(outline[:, :2], surface)
        grid = georeference.grid_for(vertices[:, :2], cell, within)
        with ThreadPoolExecutor(THREADS) as pool:
            # The photo is decoded while the depth map's rays are cast, and
            # the first blocks are mapped while it still is: only their
            # sampling waits for its pixels.
            decoding = pool.submit(self._decode, meta.path)
            depth = (georeference.depth_map_for(mapper, surface, max_range) if mask_hidden
                     else None)
            return self._write(meta, mapper, setup, grid, decoding, vertices, depth, target,
                               feedback, start, span, pool)

    @staticmethod
    def _decode(path):
        """(bands, the photo's pixels ``packed`` for sampling)."""
        image = qgis_io.read_image(path)
        return image.shape[0], georeference.packed(image)

    def _write(self, meta, mapper, setup, grid, decoding, vertices, depth, target,
               feedback, start, span, pool):
        """Blocks of rows computed on the pool's threads, written here in
        order, straight into the GeoTIFF (GDAL compresses on its own
        threads meanwhile), with overviews averaged from each block as it
        comes: memory holds a few blocks, whatever the grid's size.
        ``decoding``: the future of the photo's ``_decode``."""
        levels = [f for f in OVERVIEW_FACTORS
                  if min(grid.cols, grid.rows) // f >= OVERVIEW_MIN_CELLS]
        partial = target + ".part"

        def block(r0):
            r1 = min(r0 + BLOCK_ROWS, grid.rows)
            sources = georeference.valid_sources(mapper, mapper.surface, grid, r0, r1,
                                                 vertices[:, :2], depth)
            bands, pixels = decoding.result()
            reduced = [georeference.georeferenced_cells(sources, pixels, bands,
                                                        mapper.image_size, r1 - r0, grid.cols)]
            for _ in levels:
                reduced.append(georeference.halved(reduced[-1]))
            return r0, reduced

        starts = list(range(0, grid.rows, BLOCK_ROWS))
        ahead = [pool.submit(block, r0) for r0 in starts[:THREADS + 1]]
        try:
            bands = decoding.result()[0]
            options = CREATE_OPTIONS + ["PHOTOMETRIC=%s" % ("RGB" if bands == 3 else "MINISBLACK"),
                                        "ALPHA=YES"]
            dataset = qgis_io.gdal_call(gdal.GetDriverByName("GTiff").Create, partial, grid.cols,
                                        grid.rows, bands + 1, gdal.GDT_Byte, options)
            if dataset is None:
                raise OutputError(QT_TRANSLATE_NOOP("core", "cannot write {0}"), partial)
            dataset.SetGeoTransform(grid.geotransform)
            dataset.SetProjection(setup.target_crs.toWkt())
            if levels:
                dataset.BuildOverviews("NONE", levels)  # filled below, block by block
            band_list = list(range(1, bands + 2))
            waiting = [[] for _ in levels]  # each level's rows since its last whole tile row
            for n in range(len(starts)):
                if feedback.isCanceled():
                    for future in ahead:
                        future.cancel()
                    raise QgsProcessingException(self.tr("Cancelled."))
                r0, reduced = ahead.pop(0).result()
                if n + THREADS + 1 < len(starts):
                    ahead.append(pool.submit(block, starts[n + THREADS + 1]))
                cells = reduced[0]
                dataset.WriteRaster(0, r0, grid.cols, cells.shape[1], cells,
                                    band_list=band_list)
                dataset.FlushCache()
                last = n + 1 == len(starts)
                for k, level in enumerate(reduced[1:]):
                    waiting[k].append(level)
                    if last or sum(w.shape[1] for w in waiting[k]) >= TILE_ROWS:
                        # A whole row of the level's tiles, written and
                        # flushed at once: GDAL's dataset flush leaves the
                        # overviews' tiles to the close, which compresses
                        # them all on one thread after the last block.
                        rows = np.concatenate(waiting[k], axis=1)
                        first_row = (r0 >> (k + 1)) + level.shape[1] - rows.shape[1]
                        overview = dataset.GetRasterBand(1).GetOverview(k).GetDataset()
                        overview.WriteRaster(0, first_row, rows.shape[2], rows.shape[1],
                                             np.ascontiguousarray(rows), band_list=band_list)
                        overview.FlushCache()
                        waiting[k] = []
                feedback.setProgress(start + span * (r0 + cells.shape[1]) / grid.rows)
            dataset.FlushCache()
            dataset = None
            os.replace(partial, target)
        finally:
            dataset = None
            if os.path.exists(partial):
                os.unlink(partial)
        feedback.pushInfo(self.tr("{0}: {1} × {2} cells of {3:.3f} m").format(
            meta.photo, grid.cols, grid.rows, grid.gsd_m))
        return target
