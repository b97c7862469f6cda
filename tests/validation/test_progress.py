"""validation/progress.py: bars only on a TTY and never with PLANETHERM_NO_PROGRESS=1."""
import io

from planetherm.validation import progress as pg


class FakeTTY(io.StringIO):
    def isatty(self):
        return True


def test_disabled_off_a_tty(monkeypatch):
    monkeypatch.delenv(pg.ENV_DISABLE, raising=False)
    buf = io.StringIO()
    assert not pg.progress_enabled(buf)
    assert list(pg.progress(range(5), desc="stage", stream=buf)) == [0, 1, 2, 3, 4]
    assert buf.getvalue() == ""


def test_enabled_on_a_tty_unless_env(monkeypatch):
    monkeypatch.delenv(pg.ENV_DISABLE, raising=False)
    monkeypatch.delenv(pg.ENV_TQDM_DISABLE, raising=False)
    tty = FakeTTY()
    assert pg.progress_enabled(tty)
    with pg.progress(total=3, desc="FE temperature", unit="point", stream=tty, mininterval=0) as bar:
        for _ in range(3):
            bar.update(1)
    assert "FE temperature" in tty.getvalue()
    monkeypatch.setenv(pg.ENV_DISABLE, "1")
    tty2 = FakeTTY()
    assert not pg.progress_enabled(tty2)
    assert sum(pg.progress(range(4), stream=tty2)) == 6 and tty2.getvalue() == ""


def test_write_goes_to_stream():
    buf = io.StringIO()
    pg.write("stage done", stream=buf)
    assert buf.getvalue() == "stage done\n"


def test_tqdm_disable_and_quiet_honoured(monkeypatch):
    """tqdm's own convention TQDM_DISABLE=1, and the CLI's -q, switch the bars off on a TTY."""
    from planetherm import logs

    monkeypatch.delenv(pg.ENV_DISABLE, raising=False)
    monkeypatch.setenv(pg.ENV_TQDM_DISABLE, "1")
    tty = FakeTTY()
    assert not pg.progress_enabled(tty)
    assert sum(pg.progress(range(4), stream=tty)) == 6 and tty.getvalue() == ""
    monkeypatch.delenv(pg.ENV_TQDM_DISABLE)
    monkeypatch.setitem(logs._state, "verbosity", -1)
    assert not pg.progress_enabled(FakeTTY())
