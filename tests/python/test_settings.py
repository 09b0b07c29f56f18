"""The settings are one table (src/api/settings.c): rtlab.h's list, the
command line's options and the harness's keys all come from it or are
held to it here."""
import subprocess
from pathlib import Path

import rtlab
from rtlab import config
from rtlab.settings_doc import rewritten

ROOT = Path(__file__).resolve().parent.parent.parent
HEADER = ROOT / "include" / "rtlab.h"


def test_the_header_lists_the_settings_table_as_generated():
    text = HEADER.read_text()
    assert rewritten(text) == text, "run python3 -m rtlab.settings_doc --write include/rtlab.h"


def test_every_setting_has_a_default_and_a_description():
    for key, default, doc in rtlab.settings():
        assert key and default and len(doc) > 10, key


def test_every_setting_but_frames_has_an_option_of_its_name(rtlab_exe):
    help_text = subprocess.run([rtlab_exe, "--help"], capture_output=True, text=True).stdout
    # frames is the number of scenes the command line is given.
    missing = [k for k, _, _ in rtlab.settings() if f"--{k}" not in help_text and k != "frames"]
    assert missing == []


def test_the_harness_takes_every_setting_it_does_not_set_itself():
    keys = {k.replace("-", "_") for k, _, _ in rtlab.settings()}
    assert config.SETTINGS == keys - config.HARNESS_OWNS
    assert "integrator" in config.SETTINGS
