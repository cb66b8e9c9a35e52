"""The stall's cause, replayed on two sockets, and its fix (book/_ext/zmq_wakeup.py).

A kernel client waits on its shell socket (an asyncio poll, as nbclient's wait for a cell's
reply) while it sends on the same socket (as nbclient's Output-widget mirror does). When the
reply has arrived just before that send, the send consumes the socket's one wake-up signal:
jupyter_client's channel then leaves the poll asleep until its timeout, and the patched channel
wakes it at once.
"""

import asyncio
import sys
import time
from pathlib import Path

import zmq
import zmq.asyncio
from jupyter_client.channels import AsyncZMQSocketChannel
from jupyter_client.session import Session

sys.path.insert(0, str(Path(__file__).parents[1] / "book" / "_ext"))
import zmq_wakeup  # noqa: E402

WAIT = 2.0  # the poll's timeout: the stall, if it happens


async def _wait_after_a_send(send):
    """Seconds the poll (of timeout WAIT) lasts when its reply lands 0.2 s in, just before a
    send on its socket."""
    ctx = zmq.asyncio.Context()
    kernel, client = ctx.socket(zmq.ROUTER), ctx.socket(zmq.DEALER)
    port = kernel.bind_to_random_port("tcp://127.0.0.1")
    client.connect(f"tcp://127.0.0.1:{port}")
    session = Session()
    channel = AsyncZMQSocketChannel(client, session)
    try:
        session.send(client, "kernel_info_request")  # the request, and the peer's identity
        identity = (await kernel.recv_multipart())[0]
        start = time.monotonic()
        waiting = asyncio.ensure_future(channel.get_msg(timeout=WAIT))
        await asyncio.sleep(0.2)  # the poll is registered and sleeps on the socket's FD
        session.send(kernel, "kernel_info_reply", ident=identity)
        time.sleep(0.2)  # the reply lands, and nothing yields to the loop before the send
        send(channel, session.msg("comm_msg", content={"data": {}}))
        reply = await waiting
        assert reply["msg_type"] == "kernel_info_reply"  # it does arrive, late or not
        return time.monotonic() - start
    finally:
        client.close(linger=0)
        kernel.close(linger=0)
        ctx.term()


def test_a_send_on_the_waited_socket_wakes_the_wait():
    waited = asyncio.run(_wait_after_a_send(zmq_wakeup._send_and_wake))
    assert waited < WAIT / 2  # about 0.4 s


def test_jupyter_clients_own_send_leaves_the_wait_asleep():
    """The bug upstream (jupyter_client 8.10): when this fails, a release fixed it, and
    zmq_wakeup can go."""
    waited = asyncio.run(_wait_after_a_send(zmq_wakeup._send))
    assert waited >= WAIT  # asleep until its timeout


def locked(name):
    """The version requirements.lock pins for ``name``."""
    lock = (Path(__file__).parents[1] / "requirements.lock").read_text()
    (line,) = [x for x in lock.splitlines() if x.startswith(f"{name}==")]
    return line.split("==")[1].split()[0]


def test_the_locked_jupyter_client_is_one_the_patch_was_checked_on():
    assert locked("jupyter-client") in zmq_wakeup.TESTED


def test_the_installed_jupyter_client_passes_the_version_check():
    zmq_wakeup.check_version()  # raises on a release not in TESTED


def test_another_release_is_refused_naming_the_test_and_the_fix():
    try:
        zmq_wakeup.check_version("8.11.0")
    except zmq_wakeup.UntestedRelease as exc:
        message = str(exc)
    else:
        message = ""
    assert "8.11.0" in message
    assert zmq_wakeup.STALL_TEST in message
    assert "remove zmq_wakeup" in message
