"""The GIL is released while a frame renders, so Python threads render at
once; and rendering frame after frame does not grow the process. (How much
faster two threads are is measured in docs/performance.md, not asserted:
the tests never assert on time.)"""
import threading

import numpy as np

import illum
from test_module import SPHERE


def scene_of(shininess):
    s = illum.Scene.from_dict(SPHERE)
    s.material("m").shininess = shininess
    return s


def test_the_gil_is_released_while_rendering():
    renderer = illum.Renderer(threads=1)
    renderer.render(scene_of(20))
    # PyGILState_Check() from inside render(), on the rendering thread.
    assert renderer._gil_held_during_last_render is False


def test_threads_render_different_scenes_at_once_and_get_the_serial_images():
    scenes = [scene_of(5), scene_of(100)]
    serial = [illum.Renderer(threads=1).render(s) for s in scenes]
    results = [None, None]
    barrier = threading.Barrier(2)

    def work(i):
        r = illum.Renderer(threads=1)
        barrier.wait()
        for _ in range(5):
            results[i] = r.render(scenes[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0], serial[0]) and np.array_equal(results[1], serial[1])
    assert not np.array_equal(serial[0], serial[1])


def test_one_renderer_shared_by_threads_renders_one_frame_at_a_time():
    scene = scene_of(20)
    renderer = illum.Renderer(threads=2)
    expected = renderer.render(scene)
    out = []
    threads = [threading.Thread(target=lambda: out.append(renderer.render(scene)))
               for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 4 and all(np.array_equal(o, expected) for o in out)


def resident_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise AssertionError("no VmRSS")


def test_a_thousand_frames_do_not_grow_resident_memory():
    scene = illum.Scene.from_dict(dict(SPHERE, image={"width": 128, "height": 96}))
    renderer = illum.Renderer(threads=2)
    frame_kib = 128 * 96 * 3 * 4 / 1024  # 144 KiB
    rss_at_100 = None
    for i in range(1, 1001):
        image = renderer.render(scene, aov=("shadowmap",) if i % 2 else ())
        bytes_ = illum.encode(image[0] if isinstance(image, tuple) else image)
        del image, bytes_
        if i == 100:
            rss_at_100 = resident_kib()
    growth = resident_kib() - rss_at_100
    # A frame leaked per call would be 900 * 144 KiB = 127 MiB; allow a tenth
    # of that for the allocator's own slack.
    assert growth < 900 * frame_kib / 10, f"grew {growth} KiB over 900 frames"
