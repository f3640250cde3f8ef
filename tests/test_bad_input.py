"""Bad input of every kind, for every command: exit 2, one stderr line naming the thing, no traceback, no file touched.

Table-driven: each case is ``(id, argv, expected)``; ``{name}`` in them is replaced by a path of the kit (valid and
broken input files made once per module). Every case runs the real CLI in-process (``singingbot.cli.main``) and
checks that every file and folder of the kit is byte-for-byte unchanged afterwards (no partial output, nothing
written over an input, no pre-existing output replaced). Tests run as root, so "unwritable" outputs are paths that
fail for root too: under a regular file (not a folder) and under ``/proc``.

Cases tested elsewhere (Live Link Face fps, time offsets, truncated WAV, short motor tracks,
``--lyrics`` files, calibrate resume, CSV message wording, ``songs --sample-rate``, ``--spawn``, eval EDR of one
frame, avatar check order) are tested with their fixes, not here.
"""

import hashlib
import json
import re
import shutil

import numpy as np
import pytest

from singingbot.cli import main
from singingbot.dataset.pairs import PairedData, save_pairs
from singingbot.io.audio import write_wav
from singingbot.io.video import Mp4Writer
from singingbot.mapping.config import load_mapping_config
from singingbot.mapping.writer import write_mapping_config
from singingbot.motor_layout import load_motor_layout
from singingbot.paths import configs_dir
from singingbot.tracks import BlendshapeTrack, MotorTrack, write_blendshape_csv, write_motor_csv

PROC = "/proc/singingbot-no-such-dir"  # unwritable even for root

# --- the kit -------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def kit(tmp_path_factory):
    d = tmp_path_factory.mktemp("kit")
    rng = np.random.default_rng(0)
    sr = 16000
    t = np.arange(sr) / sr
    write_wav(d / "song.wav", 0.3 * np.sin(2 * np.pi * 220 * t), sr)
    track = BlendshapeTrack(rng.uniform(0, 0.5, (30, 52)), np.zeros((30, 3)), 30.0)
    write_blendshape_csv(track, d / "track.csv")
    rest = load_motor_layout().rest
    write_motor_csv(MotorTrack(np.repeat(rest[None], 30, axis=0), 30.0), d / "motors.csv")
    write_motor_csv(MotorTrack(np.repeat(rest[None], 10, axis=0), 30.0), d / "old.csv")
    with Mp4Writer(d / "video.mp4", 25, 64, 64) as w:
        for i in range(5):
            w.write(np.full((64, 64, 3), 40 * i, np.uint8))
    shutil.copyfile(d / "video.mp4", d / "old.mp4")
    n = 60
    pairs = PairedData(
        rng.uniform(0, 1, (n, 32)),
        rng.uniform(0, 1, (n, 52)),
        rng.uniform(-0.2, 0.2, (n, 3)),
        np.ones(n, bool),
        np.ones(n),
    )
    save_pairs(pairs, d / "pairs.npz")
    nan_pairs = PairedData(pairs.motors, pairs.weights.copy(), pairs.head_pose, pairs.detected, pairs.confidence)
    nan_pairs.weights[7, 3] = np.nan
    save_pairs(nan_pairs, d / "nanpairs.npz")
    np.savez(d / "shapes.npz", motors=np.zeros((4, 5)), weights=np.zeros((4, 52)), head_pose=np.zeros((4, 3)),
             detected=np.ones(4, bool), confidence=np.ones(4))  # fmt: skip
    from singingbot.baselines.registry import baseline_class

    model = baseline_class("rt")(seed=0)
    model.fit(pairs)
    model.save(d / "rt.npz")
    np.savez(d / "badkind.npz", meta=np.array(json.dumps({"kind": "svm", "format": 1})))
    np.savez(d / "badmeta.npz", meta=np.array("{not json"))
    shutil.copyfile(configs_dir() / "hobbs.yaml", d / "robot.yaml")
    write_mapping_config(load_mapping_config(), d / "mapping.yaml", "bad-input kit")
    text = (d / "mapping.yaml").read_text()  # the kit's mapping uses the kit's robot config
    (d / "mapping.yaml").write_text(re.sub(r"^robot: .*$", "robot: robot.yaml", text, flags=re.M))
    (d / "eval.json").write_text(
        json.dumps(
            {"edr_va_points": [[0, 0], [1, 0], [0, 1]], "edr_backend": "fer-7class-tflite+RussellMehrabian1977-VA"}
        )
    )
    from PIL import Image

    Image.fromarray(np.full((32, 32, 3), 128, np.uint8)).save(d / "portrait.png")
    header = (d / "track.csv").read_text().splitlines()[0]
    (d / "junk.txt").write_text("this is not what you think it is\n\x00\x01 garbage ,,, ;;;\n")
    (d / "junk.bin").write_bytes(rng.integers(0, 256, 4096, dtype=np.uint8).tobytes())
    (d / "pk.bin").write_bytes(b"PK\x03\x04" + rng.integers(0, 256, 300, dtype=np.uint8).tobytes())
    (d / "empty.dat").write_bytes(b"")
    (d / "headeronly.csv").write_text(header + "\n")
    (d / "semicolon.csv").write_text((d / "track.csv").read_text().replace(",", ";"))
    rows = (d / "track.csv").read_text().splitlines()
    (d / "nan.csv").write_text("\n".join([rows[0], rows[1], ",".join(["nan"] * len(rows[0].split(",")))]) + "\n")
    (d / "words.csv").write_text("\n".join([rows[0], rows[1], ",".join(["abc"] * len(rows[0].split(",")))]) + "\n")
    (d / "backwards.csv").write_text("\n".join([rows[0], rows[2], rows[1]]) + "\n")
    (d / "fewcols.csv").write_text("time,jawOpen\n0,0.5\n")
    mrows = (d / "motors.csv").read_text().splitlines()
    (d / "motors_big.csv").write_text("\n".join([mrows[0], mrows[1].split(",")[0] + ",7" * 32]) + "\n")
    (d / "motors_nan.csv").write_text("\n".join([mrows[0], mrows[1].split(",")[0] + ",nan" * 32]) + "\n")
    (d / "badyaml.yaml").write_text("a: [1, 2\nb: {\n")
    (d / "list.yaml").write_text("- 1\n- 2\n")
    (d / "unknown.yaml").write_text((d / "mapping.yaml").read_text() + "bogus_key: 1\n")
    (d / "norobot.yaml").write_text((d / "mapping.yaml").read_text().replace("robot: ", "robot: missing-"))
    (d / "badjson.json").write_text("{not json")
    (d / "afile").write_text("a regular file, not a folder\n")
    (d / "adir").mkdir()
    for ext in ("csv", "mp4", "rrd", "json", "png", "npz", "yaml"):  # folders named like the files a command writes
        (d / f"adir.{ext}").mkdir()
    (d / "adir" / "keep.txt").write_text("keep\n")
    return d


def _snapshot(folder):
    out = {}
    for p in sorted(folder.rglob("*")):
        out[str(p.relative_to(folder))] = "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def _fill(text, kit):
    """Replace ``{name}`` by the kit path of file ``name`` (or of ``name.<ext>``), ``{kit}`` by the kit folder."""
    names = {p.stem: str(p) for p in kit.iterdir() if p.is_file()}
    names.update({p.name: str(p) for p in kit.iterdir()})
    names.update({"kit": str(kit), "kit.name": kit.name})
    return re.sub(r"\{([^{}]+)\}", lambda m: names[m.group(1)], text)


def run_cli(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse usage errors
        code = exc.code
    cap = capsys.readouterr()
    return code, cap.err


# --- the table -----------------------------------------------------------------------------------------------

# Output paths that cannot be written, per command and output option: (command line with OUT, name of OUT).
OUTPUT_SITES = [
    ("map", "map {track} -o OUT.csv"),
    ("drive", "drive {song} -o OUT.csv"),
    ("extract", "extract {video} -o OUT.csv"),
    ("play-o", "play {song} --motors {motors} -o OUT.mp4"),
    ("play-motors-out", "play {song} --motors {motors} -o {kit}/new.mp4 --motors-out OUT.csv"),
    ("play-achieved-out", "play {song} --motors {motors} -o {kit}/new.mp4 --achieved-out OUT.csv"),
    ("play-rrd", "play {song} --motors {motors} -o {kit}/new.mp4 --rrd OUT.rrd"),
    ("eval-json", "eval {video} --audio {song} --json OUT.json"),
    ("eval-plot-option", "eval {video} --audio {song} --plot OUT.png"),
    ("eval-plot", "eval-plot {eval.json} -o OUT.png"),
    ("songs", "songs --n 1 -o OUT"),
    ("dataset", "dataset --fake --n 10 --workers 1 -o OUT.npz"),
    ("baselines-train", "baselines train --pairs {pairs.npz} -o OUT"),
    ("baselines-map", "baselines map --model {rt.npz} {track} -o OUT.csv"),
    ("calibrate-o", "calibrate --config {mapping.yaml} -o OUT.yaml"),
    ("calibrate-work-dir", "calibrate --config {mapping.yaml} -o {kit}/cal.yaml --work-dir OUT"),
    ("latency-write", "latency --write OUT.yaml"),
    ("avatar", "avatar {song} --portrait {portrait.png} --prompt singer -o OUT.mp4"),
]
# (kind, the OUT path, what the message says)
BAD_OUTPUTS = [
    ("not-a-folder", "{afile}/out", "{afile} is not a folder"),
    ("unwritable-proc", PROC + "/out", "cannot write in"),
    ("deep-under-file", "{afile}/a/b/out", "{afile} is not a folder"),
]

CASES = []
for site, line in OUTPUT_SITES:
    for kind, out, message in BAD_OUTPUTS:
        CASES.append(pytest.param(line.replace("OUT", out), message, id=f"output-{kind}-{site}"))
    if site not in ("songs", "baselines-train", "calibrate-work-dir"):  # these name folders: a folder is fine
        # a folder where a file is expected ("adir" exists)
        CASES.append(
            pytest.param(
                line.replace("OUT.", "{kit}/adir.").replace("OUT", "{kit}/adir"), "adir", id=f"output-is-folder-{site}"
            )
        )

# file outputs given as an existing folder (the suffix-less variants above get a suffix; these name the folder as is)
CASES += [
    pytest.param("map {track} -o {adir}", "is a folder", id="output-folder-map"),
    pytest.param("drive {song} -o {adir}", "is a folder", id="output-folder-drive"),
    pytest.param("extract {video} -o {adir}", "is a folder", id="output-folder-extract"),
    pytest.param("eval {video} --audio {song} --json {adir}", "is a folder", id="output-folder-eval-json"),
    pytest.param("baselines map --model {rt.npz} {track} -o {adir}", "is a folder", id="output-folder-baselines-map"),
    pytest.param("dataset --fake --n 10 --workers 1 -o {adir}", "is a folder", id="output-folder-dataset"),
    pytest.param("calibrate --config {mapping.yaml} -o {adir}", "is a folder", id="output-folder-calibrate"),
    pytest.param("latency --write {adir}", "is a folder", id="output-folder-latency"),
    pytest.param("songs --n 1 -o {afile}", "expected a folder, found a file", id="output-file-as-folder-songs"),
    pytest.param("baselines train --pairs {pairs.npz} -o {afile}", "expected a folder, found a file", id="output-file-as-folder-train"),
    pytest.param("calibrate --config {mapping.yaml} -o {kit}/c.yaml --work-dir {afile}", "expected a folder, found a file", id="output-file-as-folder-calibrate"),
]  # fmt: skip

# outputs that are an input of the same command (the 5 commands' clobbers first), or another output
CASES += [
    pytest.param("drive {song} -o {song}", "is also the input SONG", id="clobber-drive-song"),
    pytest.param("map {track} -o {track}", "is also the input TRACK", id="clobber-map-track"),
    pytest.param("eval {video} --audio {song} --json {video}", "is also the input VIDEO", id="clobber-eval-json-video"),
    pytest.param("play {song} --video {video} -o {video}", "is also the input --video", id="clobber-play-video"),
    pytest.param("calibrate --config {mapping.yaml} -o {mapping.yaml}", "is also the input --config", id="clobber-calibrate-config"),
    pytest.param("calibrate --config {mapping.yaml} -o {robot.yaml}", "is also the input robot config (named by --config)", id="clobber-calibrate-robot"),
    pytest.param("map {track} -o {mapping.yaml} --config {mapping.yaml}", "is also the input --config", id="clobber-map-config"),
    pytest.param("map {track} -o {kit}/../{kit.name}/track.csv", "is also the input TRACK", id="clobber-map-track-dotdot"),
    pytest.param("extract {video} -o {video}", "is also the input VIDEO", id="clobber-extract-video"),
    pytest.param("eval {video} --audio {song} --json {song}", "is also the input --audio", id="clobber-eval-json-audio"),
    pytest.param("eval {video} --audio {song} --track {track} --json {track}", "is also the input --track", id="clobber-eval-json-track"),
    pytest.param("play {song} --motors {motors} -o {kit}/n.mp4 --motors-out {motors}", "is also the input --motors", id="clobber-play-motors-out"),
    pytest.param("play {song} --track {track} -o {kit}/n.mp4 --achieved-out {track}", "is also the input --track", id="clobber-play-achieved-out"),
    pytest.param("play {song} --motors {motors} -o {kit}/n.mp4 --motors-out {kit}/x.csv --achieved-out {kit}/x.csv", "is also given as --motors-out", id="clobber-play-two-outputs"),
    pytest.param("play {song} --motors {motors} -o {kit}/n.mp4 --mapping {mapping.yaml} --motors-out {mapping.yaml}", "is also the input --mapping", id="clobber-play-mapping"),
    pytest.param("baselines map --model {rt.npz} {track} -o {track}", "is also the input TRACK", id="clobber-baselines-map-track"),
    pytest.param("baselines map --model {rt.npz} {track} -o {rt.npz}", "is also the input --model", id="clobber-baselines-map-model"),
    pytest.param("baselines train --pairs {kit}/rt.npz -o {kit}", "is also the input --pairs", id="clobber-baselines-train-pairs"),
    pytest.param("avatar {song} --portrait {portrait.png} --prompt s -o {portrait.png}", "is also the input --portrait", id="clobber-avatar-portrait"),
    pytest.param("eval-plot {eval.json} -o {eval.json}", "expected a .png/.pdf/.svg file name", id="clobber-eval-plot-json"),
    pytest.param("drive {song} -o {kit}/lnk.csv", "is also the input SONG", id="clobber-drive-via-symlink"),
]  # fmt: skip

# numeric options: validated once by the shared argument types (singingbot.cli_types)
NUMERIC = [
    ("calibrate --size 0 -o {kit}/c.yaml", "--size"),
    ("calibrate --size 101 -o {kit}/c.yaml", "--size"),
    ("calibrate --size 4096 -o {kit}/c.yaml", "--size"),
    ("calibrate --budget 0 -o {kit}/c.yaml", "--budget"),
    ("calibrate --budget -3 -o {kit}/c.yaml", "--budget"),
    ("calibrate --budget many -o {kit}/c.yaml", "--budget"),
    ("calibrate --settle 0 -o {kit}/c.yaml", "--settle"),
    ("calibrate --settle nan -o {kit}/c.yaml", "--settle"),
    ("calibrate --settle -1 -o {kit}/c.yaml", "--settle"),
    ("calibrate --settle inf -o {kit}/c.yaml", "--settle"),
    ("dataset --fake --size 0 -o {kit}/d.npz", "--size"),
    ("dataset --fake --size 255 -o {kit}/d.npz", "--size"),
    ("dataset --fake --n 0 -o {kit}/d.npz", "--n"),
    ("dataset --fake --n -5 -o {kit}/d.npz", "--n"),
    ("dataset --fake --n 1e3 -o {kit}/d.npz", "--n"),
    ("dataset --fake --workers 0 -o {kit}/d.npz", "--workers"),
    ("dataset --fake --chunk-size 0 -o {kit}/d.npz", "--chunk-size"),
    ("dataset --fake --settle 0 -o {kit}/d.npz", "--settle"),
    ("dataset --fake --settle 100 -o {kit}/d.npz", "--settle"),
    ("latency --size 101", "--size"),
    ("latency --size 0", "--size"),
    ("latency --fps 0", "--fps"),
    ("latency --fps abc", "--fps"),
    ("play {song} --motors {motors} -o {kit}/n.mp4 --size 255", "--size"),
    ("play {song} --motors {motors} -o {kit}/n.mp4 --size 0", "--size"),
    ("play {song} --motors {motors} -o {kit}/n.mp4 --fps 0", "--fps"),
    ("play {song} --motors {motors} -o {kit}/n.mp4 --fps 1000", "--fps"),
    ("play {song} --motors {motors} -o {kit}/n.mp4 --fps nan", "--fps"),
    ("map {track} -o {kit}/m.csv --fps 0", "--fps"),
    ("map {track} -o {kit}/m.csv --fps inf", "--fps"),
    ("drive {song} -o {kit}/d.csv --fps -30", "--fps"),
    ("extract {video} -o {kit}/e.csv --fps 500", "--fps"),
    ("songs --n 0 -o {kit}/songs", "--n"),
    ("songs --n -1 -o {kit}/songs", "--n"),
    ("songs --n two -o {kit}/songs", "--n"),
]
CASES += [
    pytest.param(line, message, id=f"numeric-{i:02d}-{line.split()[0]}") for i, (line, message) in enumerate(NUMERIC)
]

# input files of every kind; "{old.csv}"/"{old.mp4}" as outputs check that a failed run leaves them as they were
CASES += [
    # CSV (blendshape and motor tracks)
    pytest.param("map {kit}/missing.csv -o {old.csv}", "missing.csv", id="csv-missing"),
    pytest.param("map {empty.dat} -o {old.csv}", "empty.dat", id="csv-empty"),
    pytest.param("map {junk.txt} -o {old.csv}", "junk.txt", id="csv-junk-text"),
    pytest.param("map {junk.bin} -o {old.csv}", "junk.bin", id="csv-binary"),
    pytest.param("map {headeronly.csv} -o {old.csv}", "headeronly.csv", id="csv-header-only"),
    pytest.param("map {semicolon.csv} -o {old.csv}", "semicolon.csv", id="csv-semicolon"),
    pytest.param("map {nan.csv} -o {old.csv}", "nan.csv", id="csv-nan"),
    pytest.param("map {words.csv} -o {old.csv}", "words.csv", id="csv-words"),
    pytest.param("map {backwards.csv} -o {old.csv}", "backwards.csv", id="csv-time-backwards"),
    pytest.param("map {fewcols.csv} -o {old.csv}", "fewcols.csv", id="csv-missing-columns"),
    pytest.param("map {motors} -o {old.csv}", "motors.csv", id="csv-motors-as-blendshapes"),
    pytest.param("map {adir} -o {old.csv}", "adir", id="csv-is-folder"),
    pytest.param("play {song} --track {junk.txt} -o {old.mp4}", "junk.txt", id="csv-play-track-junk"),
    pytest.param("play {song} --motors {track} -o {old.mp4}", "track.csv", id="csv-play-blendshapes-as-motors"),
    pytest.param("play {song} --motors {motors_big.csv} -o {old.mp4}", "motors_big.csv", id="csv-play-motors-out-of-range"),
    pytest.param("play {song} --motors {motors_nan.csv} -o {old.mp4}", "motors_nan.csv", id="csv-play-motors-nan"),
    pytest.param("play {song} --motors {kit}/nope.csv -o {old.mp4}", "nope.csv", id="csv-play-motors-missing"),
    pytest.param("baselines map --model {rt.npz} {junk.txt} -o {old.csv}", "junk.txt", id="csv-baselines-map-track"),
    pytest.param("baselines map --model {rt.npz} {nan.csv} -o {old.csv}", "nan.csv", id="csv-baselines-map-nan"),
    # YAML (mapping and robot configs)
    pytest.param("map {track} -o {old.csv} --config {kit}/missing.yaml", "missing.yaml", id="yaml-missing"),
    pytest.param("map {track} -o {old.csv} --config {badyaml.yaml}", "badyaml.yaml", id="yaml-syntax"),
    pytest.param("map {track} -o {old.csv} --config {list.yaml}", "list.yaml", id="yaml-not-a-mapping"),
    pytest.param("map {track} -o {old.csv} --config {unknown.yaml}", "bogus_key", id="yaml-unknown-key"),
    pytest.param("map {track} -o {old.csv} --config {norobot.yaml}", "missing-", id="yaml-robot-missing"),
    pytest.param("map {track} -o {old.csv} --config {empty.dat}", "empty.dat", id="yaml-empty"),
    pytest.param("map {track} -o {old.csv} --config {junk.bin}", "junk.bin", id="yaml-binary"),
    pytest.param("play {song} --track {track} -o {old.mp4} --mapping {badyaml.yaml}", "badyaml.yaml", id="yaml-play-mapping"),
    pytest.param("calibrate --config {badyaml.yaml} -o {kit}/c.yaml", "badyaml.yaml", id="yaml-calibrate-config"),
    pytest.param("calibrate --config {kit}/none.yaml -o {kit}/c.yaml", "none.yaml", id="yaml-calibrate-config-missing"),
    pytest.param("latency --config {list.yaml}", "list.yaml", id="yaml-latency-config"),
    pytest.param("latency --write {badyaml.yaml}", "badyaml.yaml", id="yaml-latency-write-junk"),
    pytest.param("latency --write {mapping.yaml}", "mapping.yaml", id="yaml-latency-write-not-robot"),
    pytest.param("latency --write {kit}/none.yaml", "none.yaml", id="yaml-latency-write-missing"),
    # audio
    pytest.param("drive {kit}/missing.wav -o {old.csv}", "missing.wav", id="audio-missing"),
    pytest.param("drive {empty.dat} -o {old.csv}", "empty.dat", id="audio-empty"),
    pytest.param("drive {junk.bin} -o {old.csv}", "junk.bin", id="audio-junk"),
    pytest.param("drive {track} -o {old.csv}", "track.csv", id="audio-csv-as-song"),
    pytest.param("drive {adir} -o {old.csv}", "adir", id="audio-folder"),
    pytest.param("play {junk.bin} --motors {motors} -o {old.mp4}", "junk.bin", id="audio-play-song-junk"),
    pytest.param("play {kit}/gone.wav --motors {motors} -o {old.mp4}", "gone.wav", id="audio-play-song-missing"),
    pytest.param("eval {video} --audio {junk.bin} --json {kit}/e.json", "junk.bin", id="audio-eval-junk"),
    # video
    pytest.param("extract {kit}/missing.mp4 -o {old.csv}", "missing.mp4", id="video-missing"),
    pytest.param("extract {empty.dat} -o {old.csv}", "empty.dat", id="video-empty"),
    pytest.param("extract {junk.bin} -o {old.csv}", "junk.bin", id="video-junk"),
    pytest.param("extract {song} -o {old.csv}", "song.wav", id="video-audio-only"),
    pytest.param("play {song} --video {junk.bin} -o {old.mp4}", "junk.bin", id="video-play-junk"),
    pytest.param("eval {junk.bin} --audio {song} --json {kit}/e.json", "junk.bin", id="video-eval-junk"),
    pytest.param("eval {kit}/none.mp4 --audio {song}", "none.mp4", id="video-eval-missing"),
    pytest.param("play {song} --motors {motors} -o {kit}/r.avi", "expected a .mp4 file name", id="video-play-not-mp4"),
    pytest.param("play {song} --motors {motors} -o {kit}/r.mp4 --rrd {kit}/r.txt", "expected a .rrd file name", id="video-play-rrd-name"),
    pytest.param("eval {video} --audio {song} --plot {kit}/p.jpgx", "expected a .png/.pdf/.svg", id="video-eval-plot-name"),
    # npz: pairs and models
    pytest.param("baselines train --pairs {kit}/missing.npz -o {kit}/models", "missing.npz", id="npz-pairs-missing"),
    pytest.param("baselines train --pairs {junk.bin} -o {kit}/models", "junk.bin", id="npz-pairs-junk"),
    pytest.param("baselines train --pairs {pk.bin} -o {kit}/models", "pk.bin", id="npz-pairs-zip-junk"),
    pytest.param("baselines train --pairs {empty.dat} -o {kit}/models", "empty.dat", id="npz-pairs-empty"),
    pytest.param("baselines train --pairs {nanpairs.npz} -o {kit}/models", "NaN", id="npz-pairs-nan"),
    pytest.param("baselines train --pairs {shapes.npz} -o {kit}/models", "shapes.npz", id="npz-pairs-shapes"),
    pytest.param("baselines train --pairs {rt.npz} -o {kit}/models", "rt.npz", id="npz-pairs-is-a-model"),
    pytest.param("baselines train --pairs {pairs.npz} -o {kit}/models --methods svm", "svm", id="npz-train-unknown-method"),
    pytest.param("baselines map --model {junk.bin} {track} -o {old.csv}", "junk.bin", id="npz-model-junk"),
    pytest.param("baselines map --model {pk.bin} {track} -o {old.csv}", "pk.bin", id="npz-model-zip-junk"),
    pytest.param("baselines map --model {empty.dat} {track} -o {old.csv}", "empty.dat", id="npz-model-empty"),
    pytest.param("baselines map --model {pairs.npz} {track} -o {old.csv}", "pairs.npz", id="npz-model-is-pairs"),
    pytest.param("baselines map --model {badkind.npz} {track} -o {old.csv}", "badkind.npz", id="npz-model-kind"),
    pytest.param("baselines map --model {badmeta.npz} {track} -o {old.csv}", "badmeta.npz", id="npz-model-meta"),
    pytest.param("baselines map --model {kit}/none.npz {track} -o {old.csv}", "none.npz", id="npz-model-missing"),
    # JSON for eval-plot
    pytest.param("eval-plot {kit}/gone.json -o {kit}/f.png", "gone.json", id="json-missing"),
    pytest.param("eval-plot {badjson.json} -o {kit}/f.png", "badjson.json", id="json-junk"),
    pytest.param("eval-plot {eval.json} {eval.json} -o {kit}/f.png --labels one", "labels", id="json-label-count"),
    # model/resource files given by option
    pytest.param("eval {video} --audio {song} --syncnet-weights {kit}/none.model", "none.model", id="model-syncnet-missing"),
    pytest.param("extract {video} -o {old.csv} --bogus", "--bogus", id="usage-unknown-option"),
    pytest.param("play {song} --motors {motors} --track {track} -o {kit}/n.mp4", "--track", id="usage-exclusive-sources"),
    pytest.param("dataset --fake --executor spark -o {kit}/d.npz", "--executor", id="usage-bad-choice"),
    pytest.param("dataset --fake --order nearest -o {kit}/d.npz", "--order", id="usage-bad-order"),
]  # fmt: skip


@pytest.fixture()
def symlink_song(kit):
    link = kit / "lnk.csv"
    if not link.exists():
        link.symlink_to(kit / "song.wav")
    return link


@pytest.mark.parametrize(("line", "message"), CASES)
def test_bad_input_exit_2_one_line_nothing_touched(kit, symlink_song, capsys, line, message):
    argv = _fill(line, kit).split()
    before = _snapshot(kit)
    code, err = run_cli(argv, capsys)
    assert "Traceback" not in err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("singingbot")
    assert _fill(message, kit) in lines[0]
    assert _snapshot(kit) == before


def test_the_table_is_wide():
    """Over 100 cases, every command among them."""
    assert len(CASES) > 150
    commands = {p.values[0].split()[0] for p in CASES}
    assert commands >= {"map", "drive", "extract", "play", "eval", "eval-plot", "songs", "dataset", "baselines",
                        "calibrate", "latency", "avatar"}  # fmt: skip


def test_failed_dataset_start_does_not_block_the_next_run(tmp_path, capsys):
    """A run that fails before any chunk is finished leaves no plan that refuses a corrected rerun."""
    out = tmp_path / "d.npz"
    assert (
        run_cli(
            ["dataset", "--fake", "--n", "20", "--workers", "1", "--chunk-size", "10", "--size", "0", "-o", str(out)],
            capsys,
        )[0]
        == 2
    )
    # the same failure past argparse: a plan is written, then the rig fails before any chunk
    from singingbot.dataset.runner import build_dataset, chunk_dir_for

    def broken_rig():
        raise RuntimeError("rig cannot start")

    with pytest.raises(RuntimeError):
        build_dataset(20, out, broken_rig, workers=1, chunk_size=10)
    assert (chunk_dir_for(out) / "plan.json").is_file()
    assert main(["dataset", "--fake", "--n", "20", "--workers", "1", "--chunk-size", "10", "-q", "-o", str(out)]) == 0
    assert out.is_file()
