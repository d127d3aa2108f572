"""The module matrix of a floor code, for what draws or prints codes (the only user of qrcode)."""

import numpy as np
import qrcode


def qr_modules(payload, border=2):
    """The code's modules as a square bool array, True = dark, with a quiet zone of ``border``."""
    code = qrcode.QRCode(border=border, error_correction=qrcode.constants.ERROR_CORRECT_M)
    code.add_data(payload)
    code.make(fit=True)
    return np.array(code.get_matrix(), dtype=bool)
