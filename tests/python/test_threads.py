"""Concurrent calls from threads (the heavy calls release the GIL) give the serial results."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import wheelset_kin as wk


def test_threads_give_the_serial_results(s1002_uic60, s1002_uic60_contact, knife_edge):
    g = s1002_uic60_contact.geometry()
    jobs = [
        lambda: wk.orbit(g, 1e-3)["wavelength"],
        lambda: wk.orbit(g, 3e-3)["wavelength"],
        lambda: wk.orbit(knife_edge, 2e-3)["trajectory"]["y"],
        lambda: wk.delta_r(s1002_uic60)["delta_r"],
        lambda: wk.ContactFunctions(s1002_uic60, s1002_uic60_contact).table(0.005, 1e-4)["roll"],
        lambda: wk.centred_contact(s1002_uic60).wheel_c,
        lambda: wk.taylor_coefficients(g).yaw,
    ]
    serial = [job() for job in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for _ in range(2):
            parallel = [f.result() for f in [pool.submit(job) for job in jobs]]
            for s, p in zip(serial, parallel):
                np.testing.assert_array_equal(s, p)
