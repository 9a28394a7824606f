"""One VectorEnv shared by threads: calls wait for the one in progress (the steps agree with
the same steps made one after the other), and close() during another thread's steps waits for
the step in flight, after which the other thread gets StateError. Each test is bounded in time."""

import threading

import numpy as np
import pytest

import rocketgym

TIMEOUT = 120  # seconds: a deadlock fails the test instead of hanging the suite


def _run_threads(targets):
    errors = []

    def guard(f):
        try:
            f()
        except BaseException as e:  # noqa: B036 - reported below, with the thread's own traceback lost
            errors.append(e)

    threads = [threading.Thread(target=guard, args=(f,), daemon=True) for f in targets]
    for t in threads:
        t.start()
    for t in threads:
        t.join(TIMEOUT)
    assert not any(t.is_alive() for t in threads), "a thread is still running: deadlock"
    return errors


@pytest.mark.parametrize("num_threads", [1, 2])
def test_two_threads_stepping_one_vector_make_the_same_steps_as_one_thread(num_threads):
    n, steps = 4096, 60
    shared = rocketgym.VectorEnv(n, num_threads=num_threads)
    alone = rocketgym.VectorEnv(n, num_threads=num_threads)
    shared.reset(seed=11)
    alone.reset(seed=11)
    zeros = np.zeros(n, dtype=np.int32)
    ones = np.full(n, 5, dtype=np.int32)

    def stepper(actions):
        def run():
            for _ in range(steps):
                obs, rew, te, tr, infos = shared.step(actions)
                assert obs.shape == (n, 18) and np.isfinite(rew).all()
                shared.infos_all()
        return run

    # The same actions from both threads: whatever the interleaving, 2 * steps identical steps.
    assert _run_threads([stepper(zeros), stepper(zeros)]) == []
    for _ in range(2 * steps):
        alone.step(zeros)
    np.testing.assert_array_equal(shared.states(), alone.states())
    for k in ("episodes", "steps", "episode_return"):
        np.testing.assert_array_equal(shared.infos_all()[k], alone.infos_all()[k], err_msg=k)
    # Different actions: each step is one thread's whole step (its actions, nobody else's).
    assert _run_threads([stepper(zeros), stepper(ones), lambda: [shared.states() for _ in range(50)]]) == []
    assert int(shared.infos_all()["episodes"].sum()) >= n
    shared.close()
    alone.close()


@pytest.mark.parametrize("num_threads", [1, 2])
def test_close_while_other_threads_step_waits_for_their_step_and_then_they_get_state_error(num_threads):
    for attempt in range(5):
        v = rocketgym.VectorEnv(2048, num_threads=num_threads)
        v.reset(seed=attempt)
        started = threading.Barrier(3)
        outcomes = []

        def stepper():
            started.wait()
            actions = np.zeros(v.num_envs, dtype=np.int32)
            try:
                while True:
                    v.step(actions)
            except rocketgym.StateError as e:
                outcomes.append(str(e))

        def closer():
            started.wait()
            for _ in range(attempt + 1):
                v.infos_all()  # a few calls in between, so the close lands at different moments
            v.close()

        assert _run_threads([stepper, stepper, closer]) == []
        assert outcomes == ["the vector environment is closed"] * 2, outcomes
        assert v.closed
        v.close()  # and again: nothing to do


def test_the_extensions_vector_alone_serializes_its_calls_and_close_waits_for_a_step():
    # rocketgym._core.Vec, under VectorEnv's own lock: its calls take the C object's lock, so
    # stepping it from threads while another frees it neither crashes nor corrupts it.
    for attempt in range(5):
        m = rocketgym.Model()
        vec = rocketgym._core.Vec(m._core, 4096, 2)
        vec.reset(np.arange(4096, dtype=np.uint64), None, None)
        started = threading.Barrier(4)
        outcomes = []

        def stepper():
            started.wait()
            try:
                while True:
                    vec.step()
                    vec.infos()
            except rocketgym.StateError as e:
                outcomes.append(str(e))

        def closer():
            started.wait()
            for _ in range(attempt + 1):
                vec.states()
            vec.close()

        assert _run_threads([stepper, stepper, stepper, closer]) == []
        assert outcomes == ["the vector environment is closed"] * 3, outcomes
