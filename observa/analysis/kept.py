"""What an analysis keeps of its answers in a long-lived process (a sweep's
worker, a review, a test suite): at most so many, the oldest dropped first."""

from __future__ import annotations


class Kept(dict):
    """A dict of at most ``most`` entries: setting one more drops the oldest.

    >>> k = Kept(2)
    >>> k["a"], k["b"], k["c"] = 1, 2, 3
    >>> list(k)
    ['b', 'c']
    """

    def __init__(self, most: int):
        super().__init__()
        self.most = most

    def __setitem__(self, key, value) -> None:
        while len(self) >= self.most and key not in self:
            try:
                self.pop(next(iter(self)), None)
            except (StopIteration, RuntimeError):  # another thread emptied or changed it meanwhile
                break
        super().__setitem__(key, value)
