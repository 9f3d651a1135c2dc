"""The live page's server without a browser: a real ``lsyspipe serve`` on 127.0.0.1, asked
by http.client what a browser would ask (and what an attacker would)."""

import http.client
import shutil
import signal
import time
import urllib.parse

import pytest

from ..conftest import SPECS
from ..live import HOST, serving

pytest.importorskip("starlette")
pytestmark = pytest.mark.slow  # each starts a server: a second or so


@pytest.fixture
def specs(tmp_path):
    folder = tmp_path / "specs"
    folder.mkdir()
    for name in ("koch-curve", "fractal-plant"):
        shutil.copy(SPECS / f"{name}.yaml", folder)
    return folder


def ask(address, path, host=None):
    """The status and body of GET ``path`` (sent as it is, unnormalised)."""
    netloc = urllib.parse.urlsplit(address).netloc
    connection = http.client.HTTPConnection(netloc, timeout=30)
    connection.putrequest("GET", path, skip_host=True)
    connection.putheader("Host", host or netloc)
    connection.endheaders()
    reply = connection.getresponse()
    body = reply.read().decode("utf-8", "replace")
    connection.close()
    return reply.status, body


def test_only_the_specs_under_the_paths_are_served(specs, tmp_path):
    outside = tmp_path / "secret.yaml"
    outside.write_text((SPECS / "koch-snowflake.yaml").read_text())
    (specs / "leak.yaml").symlink_to(outside)  # a link that leads out of the folder
    with serving(specs) as (_, address):
        status, body = ask(address, "/")
        assert status == 200 and "koch-curve" in body and "leak" not in body
        for path in (
            "/spec/leak",
            "/spec/../../etc/passwd",
            "/spec/..%2F..%2Fetc%2Fpasswd",
            "/spec/%2e%2e%2fsecret",
            "/thumb/..%2Fsecret.svg",
            "/etc/passwd",
            "/spec/koch-curve/../../../secret.yaml",
        ):
            status, body = ask(address, path)
            assert status == 404, path
            assert "Koch snowflake" not in body


def test_a_request_for_another_host_is_refused(specs):
    with serving(specs) as (_, address):
        port = urllib.parse.urlsplit(address).port
        for host in ("evil.example", f"evil.example:{port}", "192.168.0.1"):
            status, _ = ask(address, "/", host=host)
            assert status == 400
        assert ask(address, "/", host=f"localhost:{port}")[0] == 200
        assert ask(address, "/", host=f"{HOST}:{port}")[0] == 200


def test_a_depth_over_the_budget_gets_the_budget_s_refusal_in_the_page_at_once(specs):
    with serving(specs) as (_, address):
        start = time.monotonic()
        status, body = ask(address, "/spec/koch-curve/view?n=40")
        assert status == 200 and time.monotonic() - start < 2
        assert "the word at n=40 would have" in body and "lower the depth to at most 12" in body
        assert 'data-good="no"' in body


def test_a_file_that_no_longer_loads_shows_its_located_problem_over_the_last_good_drawing(specs):
    spec = specs / "koch-curve.yaml"
    with serving(specs) as (_, address):
        status, good = ask(address, "/spec/koch-curve/view")
        assert status == 200 and "<svg" in good and 'data-good="yes"' in good
        spec.write_text(spec.read_text().replace("angle: 60", "angle: [60"))
        status, body = ask(address, "/spec/koch-curve/view")
        assert status == 200 and 'data-good="no"' in body
        assert f"{spec}:" in body and "<svg" in body  # located, and the last good drawing
        spec.unlink()  # a file that goes
        status, body = ask(address, "/spec/koch-curve/view")
        assert status == 404


def test_ctrl_c_stops_the_server_within_a_second_with_exit_130_even_with_a_page_listening(specs):
    with serving(specs) as (process, address):
        netloc = urllib.parse.urlsplit(address).netloc
        listening = http.client.HTTPConnection(netloc, timeout=10)
        listening.request("GET", "/events")
        assert listening.getresponse().status == 200  # an open stream of events
        start = time.monotonic()
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=5) == 130
        assert time.monotonic() - start < 1.0
        assert "interrupted" in process.stderr.read()
        listening.close()
