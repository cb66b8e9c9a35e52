"""A send on a kernel client's asyncio channel wakes a wait on that channel's socket.

The cause of the book's stall (a cell that waited one whole cell timeout, kernel and build both
idle, and then passed). nbclient waits for a cell's ``execute_reply`` with
``shell_channel.get_msg(timeout)``, a pyzmq asyncio poll of the shell socket, which sleeps until
the socket's ``zmq.FD`` turns readable. That FD is edge-triggered: it signals a new arrival
once, and any operation on the socket that processes its pending commands (a send, a recv, a
read of ``zmq.EVENTS``) consumes the signal. pyzmq's asyncio socket re-checks ``zmq.EVENTS``
after each of its own sends for this reason (pyzmq #1208), but jupyter_client's
``Session.send`` (8.10) sends through a blocking shadow of the socket, which pyzmq never sees.

nbclient does send on the shell socket while it waits on it: when a cell prints into an
``ipywidgets.Output`` widget (lib.widgets' panels draw through ``interactive_output``, which is
one), nbclient's ``OutputWidget`` mirrors each output back to the kernel with a ``comm_msg``
through ``shell_channel.send``. When the cell's ``execute_reply`` lands just before that send,
the send consumes its signal: the reply waits in the socket, the FD stays quiet, and the poll
sleeps until its timeout, when its last ``zmq_poll(0)`` finds the reply. A notebook of such
cells stalls a few cells in a hundred under load (``tests/test_zmq_wakeup.py``); with this
module, none.

The fix: after each send on an asyncio channel, read ``zmq.EVENTS`` through the asyncio socket,
which makes pyzmq schedule its handler when a message is waiting for a pending poll or recv.
No jupyter_client or nbclient release (in the locked index) fixes this; when one does, drop
this module. ``install`` refuses a jupyter_client release it was not checked against
(``TESTED``), naming the test that tells whether the release still needs it. Installed by
``setup`` for the Sphinx builds (myst-nb executes the notebooks in the build's process) and
by ``install`` for the grader.
"""

import asyncio
from importlib.metadata import version

import zmq
from jupyter_client.channels import AsyncZMQSocketChannel

_send = AsyncZMQSocketChannel.send

# the jupyter_client releases whose send is known to lose the wake-up (the test below shows it
# on each): the patch replaces that send, an internal of jupyter_client, process-wide
TESTED = ("8.10.0",)
STALL_TEST = "tests/test_zmq_wakeup.py::test_jupyter_clients_own_send_leaves_the_wait_asleep"


class UntestedRelease(RuntimeError):
    """jupyter_client is a release this patch was not checked against."""


def check_version(found=None):
    """Refuse a jupyter_client release other than ``TESTED``, saying what to do: the patch
    replaces ``AsyncZMQSocketChannel.send``, whose body a release may change or fix."""
    found = found or version("jupyter_client")
    if found not in TESTED:
        raise UntestedRelease(
            f"book/_ext/zmq_wakeup.py replaces jupyter_client's AsyncZMQSocketChannel.send, "
            f"checked on jupyter_client {', '.join(TESTED)}; this is {found}. Run {STALL_TEST}: "
            "if it fails, the release wakes the wait itself and the fix is to remove "
            "zmq_wakeup (book/_ext/zmq_wakeup.py, its two lines in book/_config.yml, its "
            "install() in the grader and the execution cache, tests/test_zmq_wakeup.py); if "
            f"it passes, add {found} to zmq_wakeup.TESTED."
        )


def _send_and_wake(self, msg):
    _send(self, msg)
    socket = self.socket
    if socket is None or socket.closed:
        return
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return  # no loop, so no asyncio wait to wake
    socket.get(zmq.EVENTS)  # pyzmq's get: schedules the handler when a waiter can proceed


def install():
    """Patch jupyter_client's asyncio channels (idempotent), on a release it was checked
    against (``check_version``)."""
    check_version()
    AsyncZMQSocketChannel.send = _send_and_wake


def setup(app):
    install()
    return {"parallel_read_safe": True, "parallel_write_safe": True}
