"""What the Python test scripts share: a check that counts its failures, and a fresh folder."""
import os
import shutil


class Checks:
    """Prints "ok: NAME" or "FAILED: NAME" for each check and counts the failures."""

    def __init__(self):
        self.failed = 0

    def __call__(self, name, ok):
        print(("ok: " if ok else "FAILED: ") + name)
        self.failed += 0 if ok else 1


def fresh_folder(work, name):
    """work/name, emptied and made again."""
    path = os.path.join(work, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path
