#!/usr/bin/env python3
"""Turns a fuzz_3mf input ("model XML \\0 config XML", or an archive) into a .3mf file for
tests/core/corpus/.  usage: wrap_3mf.py INPUT OUTPUT.3mf"""
import sys
import zipfile

data = open(sys.argv[1], 'rb').read()
if data.startswith(b'PK'):
    open(sys.argv[2], 'wb').write(data)
else:
    model, _, config = data.partition(b'\0')
    with zipfile.ZipFile(sys.argv[2], 'w', zipfile.ZIP_DEFLATED) as z:
        z.writestr('3D/3dmodel.model', model)
        if b'\0' in data:
            z.writestr('Metadata/Slic3r_PE_model.config', config)
