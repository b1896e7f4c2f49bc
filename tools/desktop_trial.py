"""The photo dock tried in the real QGIS desktop, as a user meets it
(``make desktop-trial``; issue 15's "Done when").

For each screen size (1280 × 800, then 1600 × 1000) it starts Xvfb, openbox
(a window manager: without one docks and dialogs misplace) and ``qgis`` in a
throw-away profile with the plugin unzipped from the ZIP ``make zip`` built
and enabled in the profile's QGIS3.ini.  ``tools/desktop_trial_inside.py``,
run by QGIS (``--code``), docks the Processing Toolbox and the Results
Viewer on the right, opens the dock from its toolbar, opens the sample
photos (and, when ``../shared/data`` is there, the real oblique frames with
their DSM as the ground), clicks pixels, uses map → photo, measures the
layout, runs the Processing checks and, at the first size, walks through
calibrating from control points (issues 16 and 17: a control-point layer
made in the dock, points picked with clicks in the zoomed photo and on the
map at the SfM truth of the real frames, Calibrate, the photo on the map, a
footprint half drawn) and saves screenshots; it writes what it saw to a
JSON file read here.

Prints a checklist — each defect of issue 15's trial and the walkthrough's
steps, PASS / FAIL / SKIP with what was seen — and exits 1 when a check
fails (2 when the trial itself could not run).  ``--update-docs`` also
writes the README's screenshots (docs/photo_dock*.png and the
walkthrough's docs/calibrate_in_qgis_*.png, docs/reference_footprints.png,
quantised below 300 KB).

Needs a display-less X stack: ``apt-get install -y xvfb xdotool openbox
imagemagick`` (and qgis).  Runs with /usr/bin/python3; imports no QGIS.
"""

import argparse
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INSIDE = os.path.join(ROOT, "tools", "desktop_trial_inside.py")
SAMPLE = os.path.join(ROOT, "sample_data", "paper")
SHARED = os.path.normpath(os.path.join(ROOT, "..", "shared", "data"))
DOCS = os.path.join(ROOT, "docs")
NEEDED = {"Xvfb": "xvfb", "xdotool": "xdotool", "openbox": "openbox", "import": "imagemagick",
          "convert": "imagemagick", "qgis": "qgis"}
SIZES = ((1280, 800), (1600, 1000))
MIN_VIEW_PX = 380       # the photo view's on-screen height at 1280 × 800, at least
DOC_MAX_BYTES = 300_000

# The checklist, in the order: key → name.  Layout checks are made
# here from the measures; the others come from the inside script.
CHECKLIST = (
    ("view_height", "Photo view height at 1280 × 800 (≥ %d px)" % MIN_VIEW_PX),
    ("window_height", "Main window not grown past the screen"),
    ("status_bar", "Status bar and the dock's Copy / Undo / Clear / Save points on screen"),
    ("list_min_height", "Minimum window height with the \"photos that see the map point\" "
                        "list (≤ screen; was 860 px)"),
    ("tabified", "Dock tabified with the Processing Toolbox"),
    ("oblique_note", "Footprint note of an oblique frame on a small DSM: off the DEM, not the "
                     "horizon"),
    ("nadir_off_dem", "A nadir photo wholly off the DEM says no footprint"),
    ("clear_message", "No old message after Clear"),
    ("ground_change_message", "No old message after a ground change"),
    ("message_resize", "The photo keeps its size as the message line comes and goes"),
    ("map_to_photo_dsm", "Map → photo on the DSM lands on the clicked pixel"),
    ("no_project_crs", "Map → photo with no project CRS"),
    ("second_utm_zone", "Map → photo with a second folder in another UTM zone"),
    ("fixed_z_far", "A fixed Z carried over to a far site is flagged"),
    ("photo_pattern", "One photo chosen in the dialogs (PHOTOS a folder; PHOTO_PATTERN)"),
    ("metadata_style", "photometadata output styled"),
    ("dialog_gpkg", "photometadata from its dialog to a GeoPackage file is loaded (not in "
                    "the issue; seen in this trial)"),
    ("points_style", "The dock's \"DirectGeo points\" layer styled"),
    ("no_html_message", "No \"HTML output\" message when no report"),
    ("calibrate_hscroll", "No sideways scroll in the calibrate dialog at its default size"),
    # Issues 16 and 17: the control-point walkthrough (the first size only).
    ("cp_layer", "A control-point layer made through the dock (New layer)"),
    ("cp_rows", "Control points picked with clicks in the zoomed photo and on the map"),
    ("cp_prediction", "The prediction shown while picking (a cross on the map, a crosshair in "
                      "the photo)"),
    ("cp_calibrated", "Calibrate through the dock writes a calibration and loads it"),
    ("cp_rms", "The points' RMS before → after calibrating (after smaller)"),
    ("cp_held_out", "The frame held out maps closer to the SfM truth after calibrating"),
    ("cp_table_default", "The Control points table shows its rows as the dock opens (2 at "
                         "least)"),
    ("cp_table", "After Calibrate the residuals and the whole summary can be seen (dock "
                 "widened, splitter and scroll bar dragged)"),
    ("photo_on_map", "The photo on the map over the DSM (the switch in the dock's top row)"),
    ("fp_drawing", "Footprint drawing: the next corner marked in the photo, the clicked ones "
                   "on the map"),
)
# README's walkthrough screenshots (docs/<name>.png ← the inside script's shot).
WALKTHROUGH_DOCS = (("calibrate_in_qgis_1", "11_cp_picking"),
                    ("calibrate_in_qgis_2", "12_cp_calibrated"),
                    ("calibrate_in_qgis_3", "13_photo_on_map"),
                    ("reference_footprints", "14_footprint_drawing"))


def missing_tools():
    return sorted({pkg for tool, pkg in NEEDED.items() if shutil.which(tool) is None})


def newest_zip():
    zips = sorted(glob.glob(os.path.join(ROOT, "dist", "directgeo-*.zip")), key=os.path.getmtime)
    return zips[-1] if zips else None


def make_profile(base: str, plugin_zip: str, locale: str = "") -> str:
    """A throw-away profile ``trial`` under ``base`` with the plugin unzipped
    and enabled (Processing too), in QGIS's ``locale`` when given ("ru")."""
    profile = os.path.join(base, "profiles", "trial")
    plugins = os.path.join(profile, "python", "plugins")
    os.makedirs(plugins)
    with zipfile.ZipFile(plugin_zip) as zf:
        zf.extractall(plugins)
    os.makedirs(os.path.join(profile, "QGIS"))
    with open(os.path.join(profile, "QGIS", "QGIS3.ini"), "w", encoding="utf-8") as f:
        f.write("[PythonPlugins]\ndirectgeo=true\nprocessing=true\n\n"
                "[qgis]\ncheckVersion=false\nshowTips322=false\n")
        if locale:
            f.write("\n[locale]\noverrideFlag=true\nuserLocale=%s\n" % locale)
    return profile


def start_xvfb(width: int, height: int, log):
    """Xvfb on a free display (it picks one: -displayfd); returns (process, ":n")."""
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0",
                             "%dx%dx24" % (width, height), "-nolisten", "tcp"],
                            pass_fds=(write_fd,), stdout=log, stderr=log,
                            start_new_session=True)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        raise RuntimeError("Xvfb did not start (see its log)")
    return proc, ":" + number


def stop(proc):
    """End a process group this script started (its own id), then wait."""
    if proc is None or proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=15)
    except ProcessLookupError:
        pass


def run_size(width, height, plugin_zip, out_dir, full, shared, timeout_s, only="", locale=""):
    """One desktop session at width × height; returns the inside report."""
    tag = "%dx%d" % (width, height)
    base = tempfile.mkdtemp(prefix="directgeo-trial-")
    result = os.path.join(out_dir, "%s.json" % tag)
    if os.path.exists(result):
        os.remove(result)
    log_path = os.path.join(out_dir, "%s.log" % tag)
    procs = []
    try:
        make_profile(base, plugin_zip, locale)
        with open(log_path, "w", encoding="utf-8") as log:
            xvfb, display = start_xvfb(width, height, log)
            procs.append(xvfb)
            env = {k: v for k, v in os.environ.items()
                   if k not in ("QT_QPA_PLATFORM", "QGIS_CUSTOM_CONFIG_PATH",
                                "QGIS_PLUGINPATH")}
            xdg = os.path.join(base, "xdg")
            os.makedirs(xdg, mode=0o700)
            env.update(DISPLAY=display, QT_QPA_PLATFORM="xcb", XDG_RUNTIME_DIR=xdg,
                       DIRECTGEO_TRIAL_JSON=result, DIRECTGEO_TRIAL_OUT=out_dir,
                       DIRECTGEO_TRIAL_TAG=tag, DIRECTGEO_TRIAL_SAMPLE=SAMPLE,
                       DIRECTGEO_TRIAL_ROOT=ROOT, DIRECTGEO_TRIAL_ONLY=only,
                       DIRECTGEO_TRIAL_SHARED=shared, DIRECTGEO_TRIAL_FULL="1" if full else "0")
            procs.append(subprocess.Popen(["openbox"], env=env, stdout=log, stderr=log,
                                          start_new_session=True))
            time.sleep(1.0)
            qgis = subprocess.Popen(
                ["qgis", "--profiles-path", base, "--profile", "trial", "--nologo",
                 "--noversioncheck", "--code", INSIDE],
                env=env, stdout=log, stderr=log, start_new_session=True)
            procs.append(qgis)
            report = wait_report(result, qgis, timeout_s)
    finally:
        for proc in reversed(procs):
            stop(proc)
        shutil.rmtree(base, ignore_errors=True)
    report.setdefault("log", log_path)
    return report


def wait_report(path, qgis, timeout_s):
    deadline = time.monotonic() + timeout_s
    report = {}
    while time.monotonic() < deadline:
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                try:
                    report = json.load(f)
                except ValueError:
                    report = {}
            if report.get("finished"):
                return report
        if qgis.poll() is not None:
            report.setdefault("error", "QGIS ended (exit %s) before the trial finished"
                              % qgis.returncode)
            return report
        time.sleep(1.0)
    report.setdefault("error", "the trial did not finish within %d s" % timeout_s)
    return report


def layout_checks(tag, report):
    """The layout checks of one size from its measures: [(key, status, saw)]."""
    measures = report.get("measures", {})
    screen_h = int(tag.split("x")[1])
    rows = []
    states = [(k, m) for k, m in measures.items() if isinstance(m, dict) and "frame_height" in m]
    if not states:
        return rows
    with_list = measures.get("map_to_photo_list") or states[-1][1]
    view = with_list.get("view_on_screen_height")
    views = ", ".join("%s %s" % (k, m.get("view_on_screen_height")) for k, m in states)
    saw = ("photo view %s px on screen (%s px tall, %s px wide) with the map point's list "
           "shown; in each state: %s" % (view, with_list.get("view_height"),
                                         with_list.get("view_width"), views))
    # The bound is the at 1280 × 800; at other sizes it is told only.
    rows.append(("view_height", (view is not None and view >= MIN_VIEW_PX)
                 if tag == "1280x800" else None, saw))
    heights = {k: m["frame_height"] for k, m in states}
    before = measures.get("before_dock_frame_height")
    rows.append(("window_height", max(heights.values()) <= screen_h,
                 "main window frame %s px before the dock, then %s (screen %d px)" % (
                     before, ", ".join("%s %d" % kv for kv in heights.items()), screen_h)))
    off = ["%s: status bar %s%s" % (k, "on screen" if m["status_bar_on_screen"] else
                                    "OFF screen %s" % m["status_bar"],
                                    "".join("; %s off screen" % b for b, on in
                                            m["buttons_on_screen"].items() if not on))
           for k, m in states]
    bad = [k for k, m in states if not m["status_bar_on_screen"]
           or not all(m["buttons_on_screen"].values())
           or len(m["buttons_on_screen"]) < 4]
    rows.append(("status_bar", not bad, "; ".join(off) if bad else
                 "on screen in all %d states (buttons found: %s)" % (
                     len(states), sorted(states[-1][1]["buttons_on_screen"]))))
    listed = {k: m["min_height"] for k, m in states if "map_to_photo" in k}
    min_h = max(listed.values()) if listed else None
    rows.append(("list_min_height", min_h is not None and min_h <= screen_h,
                 "minimum window height with the list %s px (%s; screen %d px)" % (
                     min_h, ", ".join("%s %d" % kv for kv in listed.items()), screen_h)))
    return rows


def checklist(reports):
    """[(key, name, status, [saw per size])] in CHECKLIST's order."""
    found = {}
    for tag, report in reports.items():
        for key, ok, saw in layout_checks(tag, report):
            found.setdefault(key, []).append(
                (tag, {True: "PASS", False: "FAIL", None: "INFO"}[ok], saw))
        for c in report.get("checks", []):
            found.setdefault(c["key"], []).append((tag, c["status"], c["saw"]))
    rows = []
    for key, name in CHECKLIST:
        seen = found.pop(key, [])
        statuses = {s for _, s, _ in seen}
        status = ("FAIL" if "FAIL" in statuses else "PASS" if "PASS" in statuses
                  else "SKIP" if "SKIP" in statuses else "MISSING")
        rows.append((key, name, status, seen))
    for key, seen in found.items():  # a check the inside script adds later
        statuses = {s for _, s, _ in seen}
        rows.append((key, key, "FAIL" if "FAIL" in statuses else "PASS", seen))
    return rows


def update_docs(reports):
    """README's screenshots: the whole screen at each size, the dock at
    1600 × 1000 (the real frames when they were shown) as docs/photo_dock.png,
    and the control-point walkthrough at 1280 × 800 (WALKTHROUGH_DOCS)."""
    written = []
    for tag, report in reports.items():
        shots = report.get("screenshots", {})
        full = shots.get("06_p4rtk_map_to_photo") or shots.get("03_sample_map_to_photo")
        if full:
            written.append(small_png(full["path"], None,
                                     os.path.join(DOCS, "photo_dock_%s.png" % tag)))
        if tag == "1600x1000":
            crop = (shots.get("06_p4rtk_map_to_photo") or shots.get("03_sample_map_to_photo"))
            if crop and crop.get("crop"):
                written.append(small_png(crop["path"], crop["crop"],
                                         os.path.join(DOCS, "photo_dock.png")))
    # The walkthrough's, at 1280 × 800 (where it ran), cropped to the map and the dock.
    walked = reports.get("1280x800", {}).get("screenshots", {})
    for name, key in WALKTHROUGH_DOCS:
        if key in walked:
            written.append(small_png(walked[key]["path"], walked[key]["crop"],
                                     os.path.join(DOCS, name + ".png")))
    return written


def small_png(source, crop, target):
    """``source`` (cropped to ``crop`` = x, y, w, h) as a PNG under
    DOC_MAX_BYTES: quantised, then smaller until it fits."""
    args = ["convert", source]
    if crop:
        x, y, w, h = crop
        args += ["-crop", "%dx%d+%d+%d" % (w, h, x, y), "+repage"]
    for scale in (100, 85, 70, 60, 50):
        subprocess.run(args + ["-resize", "%d%%" % scale, "-colors", "192", "-strip",
                               "PNG8:" + target], check=True)
        if os.path.getsize(target) <= DOC_MAX_BYTES:
            break
    return "%s (%d KB)" % (os.path.relpath(target, ROOT), os.path.getsize(target) // 1024)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", default=os.path.join(ROOT, ".build", "desktop-trial"),
                        help="folder of the screenshots, logs and JSON reports")
    parser.add_argument("--zip", help="the plugin ZIP (default: the newest dist/directgeo-*.zip)")
    parser.add_argument("--sizes", default=",".join("%dx%d" % s for s in SIZES),
                        help="screen sizes, the first gets the full checks (default %(default)s)")
    parser.add_argument("--no-shared", action="store_true",
                        help="ignore ../shared/data even when present")
    parser.add_argument("--timeout", type=int, default=600, help="seconds per size")
    parser.add_argument("--walkthrough-only", action="store_true",
                        help="only the control-point walkthrough (a quicker run while "
                             "working on it; its checks only)")
    parser.add_argument("--russian", action="store_true",
                        help="only QGIS in Russian with the dock open on the sample photos "
                             "(docs/russian_desktop.png with --update-docs); no checklist")
    parser.add_argument("--update-docs", action="store_true",
                        help="also write docs/photo_dock*.png from the screenshots")
    args = parser.parse_args(argv)

    missing = missing_tools()
    if missing:
        print("desktop trial: missing %s: apt-get install -y %s" % (
            ", ".join(t for t, p in NEEDED.items() if p in missing), " ".join(missing)))
        return 2
    plugin_zip = args.zip or newest_zip()
    if not plugin_zip or not os.path.isfile(plugin_zip):
        print("desktop trial: no plugin ZIP: run `make zip` first (or give --zip)")
        return 2
    shared = "" if args.no_shared or not os.path.isdir(SHARED) else SHARED
    out_dir = os.path.abspath(args.output)
    os.makedirs(out_dir, exist_ok=True)
    sizes = [tuple(int(v) for v in s.split("x")) for s in args.sizes.split(",")]
    print("desktop trial: %s, QGIS %s, shared data %s, output %s" % (
        os.path.relpath(plugin_zip, ROOT), qgis_version(), shared or "absent", out_dir))

    if args.russian:
        report = run_size(1280, 800, plugin_zip, out_dir, False, "", args.timeout, "russian",
                          "ru")
        shots = report.get("screenshots", {})
        shot = shots.get("russian", {}).get("path")
        toolbox = shots.get("russian_toolbox", {}).get("path")
        print("Russian desktop: %s" % (shot or "no screenshot (see the log)"))
        if shot and toolbox and args.update_docs:
            # The right column of each: the dock, then the Toolbox's DirectGeo group.
            target = os.path.join(DOCS, "russian_desktop.png")
            subprocess.run(["convert", "(", shot, "-crop", "320x640+960+160", "+repage", ")",
                            "(", toolbox, "-crop", "320x640+960+160", "+repage", ")",
                            "+append", "-colors", "128", target], check=True)
            print("docs: %s (%d KB)" % (os.path.relpath(target, ROOT),
                                        os.path.getsize(target) // 1000))
        return 0 if shot else 1

    reports = {}
    for i, (w, h) in enumerate(sizes):
        started = time.monotonic()
        report = run_size(w, h, plugin_zip, out_dir, i == 0, shared, args.timeout,
                          "walkthrough" if args.walkthrough_only else "")
        reports["%dx%d" % (w, h)] = report
        print("%dx%d: %.0f s, %d screenshots%s" % (
            w, h, time.monotonic() - started, len(report.get("screenshots", {})),
            "" if not report.get("error") else "\n  TRIAL ERROR: " + report["error"].strip()
            .replace("\n", "\n  ")))

    rows = checklist(reports)
    print("\nChecklist (issue 15's trial; issues 16 and 17's walkthrough):")
    for key, name, status, seen in rows:
        print("%-7s %s [%s]" % (status, name, key))
        for tag, s, saw in seen:
            print("        %s %s: %s" % (tag, s, saw))
    for tag, report in reports.items():
        print("\nScreenshots %s: %s" % (tag, ", ".join(
            os.path.basename(s["path"]) for s in report.get("screenshots", {}).values())))
    for tag, report in reports.items():
        if report.get("qgis_log"):
            print("\nQGIS's warnings %s (%d):\n  %s" % (tag, len(report["qgis_log"]), "\n  ".join(
                m.replace("\n", "\n    ") for m in report["qgis_log"][:12])))
    if args.update_docs:
        print("docs: " + ", ".join(update_docs(reports)))
    failed = [key for key, _, status, _ in rows if status in ("FAIL", "MISSING")]
    errors = [tag for tag, r in reports.items() if r.get("error")]
    print("\n%d checks: %d PASS, %d FAIL, %d SKIP%s" % (
        len(rows), sum(r[2] == "PASS" for r in rows), len(failed),
        sum(r[2] == "SKIP" for r in rows), "; trial errors at " + ", ".join(errors)
        if errors else ""))
    return 2 if errors else 1 if failed else 0


def qgis_version():
    try:
        out = subprocess.run(["qgis", "--version"], capture_output=True, text=True, timeout=60,
                             env=dict(os.environ, QT_QPA_PLATFORM="offscreen"))
        return (out.stdout.strip().splitlines() or ["?"])[0]
    except (OSError, subprocess.SubprocessError):
        return "?"


if __name__ == "__main__":
    sys.exit(main())
