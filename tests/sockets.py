"""The listening TCP sockets of a process and its descendants, read from /proc (as ``ss -ltnp`` does)."""
import glob
import os


def _listening_inodes():
    """Socket inodes in the LISTEN state (TCP, IPv4 and IPv6) -> local address (hex, as /proc gives it)."""
    inodes = {}
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            rows = open(table).read().splitlines()[1:]
        except OSError:
            continue
        inodes.update({r.split()[9]: r.split()[1] for r in rows if r.split()[3] == "0A"})
    return inodes


def listening_sockets(pid):
    """The listening sockets a process (and its threads) holds open.

    Parameters
    ----------
    pid : int

    Returns
    -------
    list of str
        Their local addresses as ``IP:port`` (IPv4 dotted; IPv6 in /proc's hex).
    """
    listening, found = _listening_inodes(), []
    for fd in glob.glob(f"/proc/{pid}/fd/*"):
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:[") and target[8:-1] in listening:
            found.append(_address(listening[target[8:-1]]))
    return found


def _address(hex_address):
    ip, port = hex_address.split(":")
    if len(ip) == 8:                                   # IPv4, little-endian
        ip = ".".join(str(int(ip[k:k + 2], 16)) for k in (6, 4, 2, 0))
    return f"{ip}:{int(port, 16)}"


def descendants(pid):
    """The process ids of a process's children, grandchildren, … (list of int)."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        for task in glob.glob(f"/proc/{p}/task/*/children"):
            try:
                kids = [int(k) for k in open(task).read().split()]
            except OSError:
                continue
            out += kids
            todo += kids
    return out
