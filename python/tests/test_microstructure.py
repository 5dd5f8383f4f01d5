"""validation/generate-microstructure: the committed scene is what the seeded generator writes, and its balls are
disjoint, inside the free length and clear of the clamp."""
import json
import subprocess
import sys

from conftest import ROOT


def test_the_committed_microstructure_is_reproduced_by_its_seed_and_its_balls_are_disjoint(tmp_path):
    out = tmp_path / "microstructure.json"
    result = subprocess.run([sys.executable, str(ROOT / "validation" / "generate-microstructure"), "-o", str(out)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    generated = json.loads(out.read_text())
    assert generated == json.loads((ROOT / "examples" / "microstructure.json").read_text())
    balls = [s for s in generated["shapes"] if s["type"] == "sphere"]
    assert len(balls) >= 20
    voxel = generated["grid"]["voxel_size"]
    for i, a in enumerate(balls):
        c, r = a["centre"], a["radius"]
        assert 0.1 + r <= c[0] + 1e-9 and c[0] + r <= 2.0 + 1e-9
        assert r <= c[1] + 1e-9 <= 0.4 - r + 2e-9 and r <= c[2] + 1e-9 <= 0.4 - r + 2e-9
        for b in balls[i + 1:]:
            gap = sum((x - y) ** 2 for x, y in zip(c, b["centre"])) ** 0.5 - r - b["radius"]
            assert gap >= 0.5 * voxel - 1e-3, (a["name"], b["name"], gap)
