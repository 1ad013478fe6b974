#!/usr/bin/python3
"""The view in a real browser (headless Chromium through chromedriver, python3-selenium).

    browser_check.py live   URL OUT_PREFIX
    browser_check.py replay URL OUT_PREFIX RUN_FOLDER SEEK_STEP

Everything is read FROM THE PAGE: window.swarmView (what the page says it drew) and the
canvas pixels (what it did draw). `live` pauses the page mid-mission and writes what it
saw to OUT_PREFIX.json (the run folder is checked against it after the mission, by
check_live below, since trajectories.csv is complete only then). `replay` checks at
once: the UAVs at the cells of trajectories.csv for the shown step, a seek to
SEEK_STEP, that switching UAV and layer changes the heat map. Screenshots:
OUT_PREFIX-*.png. Exit 0 pass, 1 fail.

    browser_check.py check-live OUT_PREFIX.json RUN_FOLDER
"""
import csv
import json
import sys
import time

# What the page draws a UAV with (view/page/index.html: fillStyle "#ff5").
UAV_RGB = (255, 255, 85)


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,900", "--no-proxy-server", "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1"):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def wait(driver, js, timeout=20.0, what="the page"):
    t0 = time.time()
    while time.time() - t0 < timeout:
        v = driver.execute_script(js)
        if v:
            return v
        time.sleep(0.05)
    fail("timed out waiting for " + what + ": " + js)


# The page's own drawing state and pixels. heatHash: FNV-1a of the heat canvas pixels.
PAGE_STATE = """
const S = window.swarmView;
if (!S || !S.drawn || !S.info) return null;
const heat = document.getElementById('heat'), ov = document.getElementById('overlay');
const hd = heat.getContext('2d').getImageData(0, 0, heat.width, heat.height).data;
let h = 2166136261;
for (let i = 0; i < hd.length; i += 4) { h ^= hd[i] | (hd[i+1] << 8) | (hd[i+2] << 16); h = Math.imul(h, 16777619) >>> 0; }
return {step: S.drawn.step, uav: S.drawn.uav, layer: S.drawn.layer, uavs: S.drawn.uavs, heat: S.drawn.heat,
        heatHash: h, width: ov.width, height: ov.height, cells_x: S.info.cells_x, cells_y: S.info.cells_y,
        team_size: S.info.team_size, follow: S.follow, mode: S.info.mode};
"""

PIXEL = """
const c = document.getElementById('overlay').getContext('2d');
return Array.from(c.getImageData(arguments[0], arguments[1], 1, 1).data);
"""


def state(driver):
    return driver.execute_script(PAGE_STATE)


def truth_cells(run, step):
    """{agent: (m, n)} of trajectories.csv at `step`."""
    cells = {}
    with open(run + "/trajectories.csv", newline="") as f:
        for row in csv.DictReader(f):
            if int(row["step"]) == step:
                cells[int(row["agent"])] = (int(row["m"]), int(row["n"]))
    return cells


def uav_pixels(driver, st, cells):
    """For each truth cell: the overlay pixel at the cell centre is the UAV colour."""
    px = st["width"] / st["cells_x"]
    bad = []
    for agent, (m, n) in sorted(cells.items()):
        x, y = int((m - 0.5) * px), int((st["cells_y"] - n + 0.5) * px)
        rgba = driver.execute_script(PIXEL, x, y)
        if any(abs(a - b) > 40 for a, b in zip(rgba[:3], UAV_RGB)) or rgba[3] < 200:
            bad.append((agent, (m, n), rgba))
    return bad


def check_drawn(st, cells):
    drawn = {u["id"]: (u["m"], u["n"]) for u in st["uavs"]}
    if drawn != cells:
        fail(f"step {st['step']}: the page drew {drawn}, trajectories.csv has {cells}")


def select(driver, element_id, value):
    from selenium.webdriver.support.ui import Select
    Select(driver.find_element("id", element_id)).select_by_value(value)


def switching(driver, prefix, uavs_differ=None):
    """UAV 1 -> 2 and probability -> uncertainty each change the drawn heat map. Whether UAV
    1's and UAV 2's probability maps differ at the step depends on the step (connected,
    they converge to one map: equal at steps 30-45 and 84-92 of the test's mission), so
    `uavs_differ` says what the recording has there; None (live: the recording is not
    written yet): the hashes are returned and check_live compares them with it."""
    base = state(driver)
    select(driver, "uav", "2")
    s2 = wait(driver, "const s = window.swarmView; return s.drawn && s.drawn.uav === 2 ? 1 : null", what="UAV 2")
    other_uav = state(driver)
    select(driver, "layer", "uncertainty")
    wait(driver, "const s = window.swarmView; return s.drawn && s.drawn.layer === 'uncertainty' ? 1 : null", what="layer")
    other_layer = state(driver)
    driver.save_screenshot(prefix + "-uav2-uncertainty.png")
    print(f"heat map hashes at step {base['step']}: uav1/probability {base['heatHash']}, "
          f"uav2/probability {other_uav['heatHash']}, uav2/uncertainty {other_layer['heatHash']}")
    if not (base["heat"]["values"] and other_uav["heat"]["values"] and other_layer["heat"]["values"]):
        fail("a heat map was not drawn (no grid for the step)")
    if other_uav["step"] != base["step"] or other_layer["step"] != base["step"]:
        fail("the step changed while switching")
    if uavs_differ is not None:
        check_uav_switch(base["step"], base["heatHash"], other_uav["heatHash"], uavs_differ)
    if other_layer["heatHash"] == other_uav["heatHash"]:
        fail("switching probability -> uncertainty did not change the heat map")
    select(driver, "uav", "1")
    select(driver, "layer", "probability")
    wait(driver, "const s = window.swarmView; return s.drawn && s.drawn.uav === 1 && s.drawn.layer === 'probability' ? 1 : null")
    return base["heatHash"], other_uav["heatHash"]


def check_uav_switch(step, hash1, hash2, differ):
    """The drawn heat maps of UAV 1 and UAV 2 differ exactly when their recorded maps do."""
    if differ and hash1 == hash2:
        fail(f"step {step}: switching UAV 1 -> 2 did not change the heat map (the recorded maps differ)")
    if not differ and hash1 != hash2:
        fail(f"step {step}: UAV 1 and UAV 2 drawn differently, their recorded maps are equal")


def recorded_maps_differ(run, step):
    """Whether UAV 1's and UAV 2's probability maps differ at `step` in the run's recording."""
    import os
    import numpy as np
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "launch", "tools"))
    import swarmrun
    r = swarmrun.load_run(run)
    return not np.array_equal(r.map("probability", 1, step), r.map("probability", 2, step))


def live(url, prefix):
    d = browser()
    try:
        d.get(url)
        wait(d, "const s = window.swarmView; return s && s.drawn && s.drawn.step > 20 ? 1 : null", 40, "step 20 live")
        d.find_element("id", "play").click()  # pause: the page stops following the mission
        wait(d, "return window.swarmView.follow === false ? 1 : null")
        time.sleep(0.5)  # the view keeps receiving; the page must stay on its step
        st = state(d)
        d.save_screenshot(prefix + "-live.png")
        time.sleep(0.5)
        st2 = state(d)
        if st2["step"] != st["step"]:
            fail(f"paused at step {st['step']}, the page moved on to {st2['step']}")
        # The UAV pixels where the page says it drew them (checked against the file later).
        px = st["width"] / st["cells_x"]
        pixels = {u["id"]: d.execute_script(PIXEL, int((u["m"] - 0.5) * px), int((st["cells_y"] - u["n"] + 0.5) * px))
                  for u in st["uavs"]}
        hashes = switching(d, prefix)
        info = d.execute_script("return window.swarmView.info")
        with open(prefix + ".json", "w") as f:
            json.dump({"state": st, "pixels": pixels, "last_when_paused": info["last"], "uav_hashes": hashes}, f)
        print(f"live: paused at step {st['step']} (the view held up to {info['last']}), {len(st['uavs'])} UAVs drawn")
    finally:
        d.quit()


def check_live(saved, run):
    with open(saved) as f:
        s = json.load(f)
    st = s["state"]
    cells = truth_cells(run, st["step"])
    if len(cells) != st["team_size"]:
        fail(f"trajectories.csv has {len(cells)} UAVs at step {st['step']}, the team is {st['team_size']}")
    check_drawn(st, cells)
    for agent, rgba in s["pixels"].items():
        if any(abs(a - b) > 40 for a, b in zip(rgba[:3], UAV_RGB)):
            fail(f"no UAV pixel at UAV {agent}'s cell: {rgba}")
    differ = recorded_maps_differ(run, st["step"])
    check_uav_switch(st["step"], *s["uav_hashes"], differ)
    print(f"live: the {len(cells)} UAVs drawn at step {st['step']} are at the cells of trajectories.csv; "
          f"UAV 1 -> 2 drew {'another' if differ else 'the same'} heat map, as recorded")


def replay(url, prefix, run, seek):
    d = browser()
    try:
        d.get(url)
        wait(d, "const s = window.swarmView; return s && s.drawn ? 1 : null", 20, "the first step")
        st = state(d)
        if st["mode"] != "replay":
            fail("not a replay: " + st["mode"])
        cells = truth_cells(run, st["step"])
        check_drawn(st, cells)
        bad = uav_pixels(d, st, cells)
        if bad:
            fail(f"step {st['step']}: no UAV pixel at {bad}")
        # Seek: type the step, press seek.
        box = d.find_element("id", "seekto")
        box.clear()
        box.send_keys(str(seek))
        d.find_element("id", "go").click()
        wait(d, f"const s = window.swarmView; return s.drawn && s.drawn.step === {seek} ? 1 : null", 10, f"step {seek}")
        time.sleep(0.3)  # paused by the seek: it stays there
        st = state(d)
        if st["step"] != seek:
            fail(f"after seek to {seek} the page shows {st['step']}")
        cells = truth_cells(run, seek)
        if len(cells) != st["team_size"]:
            fail(f"trajectories.csv has {len(cells)} UAVs at step {seek}")
        check_drawn(st, cells)
        bad = uav_pixels(d, st, cells)
        if bad:
            fail(f"step {seek}: no UAV pixel at {bad}")
        d.save_screenshot(prefix + "-replay.png")
        switching(d, prefix, recorded_maps_differ(run, seek))
        # One step forward with the button.
        d.find_element("id", "fwd").click()
        wait(d, f"const s = window.swarmView; return s.drawn && s.drawn.step === {seek + 1} ? 1 : null", 10, "step +1")
        check_drawn(state(d), truth_cells(run, seek + 1))
        print(f"replay: {len(cells)} UAVs at the cells of trajectories.csv at steps 0, {seek}, {seek + 1}; seek and step work")
    finally:
        d.quit()


def main(argv):
    if len(argv) == 4 and argv[1] == "live":
        live(argv[2], argv[3])
    elif len(argv) == 6 and argv[1] == "replay":
        replay(argv[2], argv[3], argv[4], int(argv[5]))
    elif len(argv) == 4 and argv[1] == "check-live":
        check_live(argv[2], argv[3])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
