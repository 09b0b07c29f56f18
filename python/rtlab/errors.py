"""The exception library errors become."""


class RtlabError(Exception):
    """A librtlab call failed; .code is its rtl_error, str() its message."""

    CODES = {1: "invalid argument", 2: "invalid scene", 3: "i/o", 4: "out of memory", 5: "cancelled", 6: "unsupported"}

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code
        self.kind = self.CODES.get(code, "error")
