"""The DMIS vocabulary: statement words, their minor words, label kinds and functions.

The front end needs it to split ``FEAT/CIRCLE,...`` into a major and a minor word, and
the binder to tell a statement outside gmpc's subset (named as such) from a misspelling.
The words are those of ANSI/DMIS 105.2 (DMIS 5.x); the subset is documented statement by
statement in ``docs/dmis.md``.
"""

from __future__ import annotations

__all__ = ["FEATURE_TYPES", "MINORS", "OPTIONAL_MINOR", "OUTSIDE_MINORS", "DMIS_MAJORS",
           "LABEL_KINDS", "OUTSIDE_LABEL_KINDS", "FUNCTIONS", "RELATIONS", "TYPES",
           "SCOPES"]

FEATURE_TYPES = ("POINT", "LINE", "PLANE", "CIRCLE", "ARC", "CYLNDR", "SPHERE", "CONE")

# Statement words whose first argument, when it is a word, is their minor word.
MINORS: dict[str, tuple[str, ...]] = {
    "FEAT": FEATURE_TYPES,
    "MEAS": FEATURE_TYPES,
    "RMEAS": FEATURE_TYPES,
    "CONST": ("POINT", "LINE", "PLANE", "CIRCLE", "ARC", "CYLNDR", "SPHERE"),
    "TOL": ("FLAT", "STRGHT", "CIRLTY", "CYLCTY", "PARLEL", "PERPEND", "ANGLB", "DIAM",
            "DISTB", "POS", "PROFL", "PROFS", "CONCEN", "COAXIAL"),
    "GEOALG": FEATURE_TYPES,
    "UNITS": ("MM", "INCH"),
    "MODE": ("PROG", "MAN", "AUTO"),
    "PRCOMP": ("ON", "OFF"),
    "SNSDEF": ("PROBE",),
    "SNSET": ("APPRCH", "SEARCH", "RETRCT", "DEPTH"),
    "FEDRAT": ("MESVEL", "POSVEL", "SCNVEL"),
    "PTMEAS": ("CART", "POL"),
    "ROTATE": ("XAXIS", "YAXIS", "ZAXIS"),
    "TEXT": ("OPER", "OUTFIL"),
    "DEVICE": ("STOR",),
    "GOTO": ("INCR",),
    "DATSET": ("MCS",),
}
# Of those, the statements whose first word is a minor only when it is one of theirs:
# GOTO/XP,YP,ZP moves to three variables, DATSET/DAT(A),... has no minor.
OPTIONAL_MINOR = frozenset({"GOTO", "DATSET"})

# Minor words of DMIS 5.3 that gmpc's subset leaves out, so that their message says so.
OUTSIDE_MINORS: dict[str, tuple[str, ...]] = {
    "FEAT": ("TORUS", "ELLIPS", "ELONGCYL", "GCURVE", "GSURF", "PARPLN", "PATERN", "RCTNGL",
             "REVSURF", "SYMPLN", "EDGEPT", "COMPOUND", "OBJECT", "CPARLN", "SPHRADSEG",
             "TORRADSEG"),
    "TOL": ("ANGL", "ANGLR", "ANGLWRT", "COMPOS", "CORTOL", "CPROFL", "CPROFS", "CRNOUT",
            "DISTWRT", "GTOL", "PROFP", "RAD", "SYM", "TRNOUT", "USETOL", "WIDTH"),
    "UNITS": ("FEET", "METER", "CM"),
    "SNSDEF": ("VIDEO", "INFRED", "NONCON", "POINT", "BUILD"),
    "SNSET": ("CLRSRF", "DEPTH2", "VA", "VL", "VW", "FOCUSY", "FOCUSN"),
    "TEXT": ("QUERY", "MAN", "DISPLY"),
    "DEVICE": ("PRINT", "TERM", "INCR"),
    "GOTO": ("ARM", "AXIS", "POL"),
    "PTMEAS": ("VEC",),
    "MODE": ("SURF",),
}

# Every statement word of DMIS 5.3 (those of the subset and those outside it).
DMIS_MAJORS = frozenset("""
ACLRAT ALGDEF ASSIGN BADTST BOUND CALIB CALL CASE CLMPID CLMPSN CLOSE CMPNTGRP CNFRMRUL
CONST CRGDEF CRMODE CROSCL CRSLCT CUTCOM CZONE CZSLCT DATDEF DATSET DATTRGDEF DECL DECPL
DELETE DEVICE DFTCAS DISPLY DMEHW DMEID DMESWI DMESWV DMISMD DMISMN DO ELSE ENDAS
ENDCAS ENDDO ENDFIL ENDGO ENDIF ENDMAC ENDMDL ENDMES ENDSEL ENDSIMREQT ENDX EQUATE ERROR
EVAL EXTENS EXTFIL FEAT FEDRAT FILDEF FILNAM FINPOS FIXTID FIXTSN FLY FROM GECOMP GEOALG
GOHOME GOTARG GOTO GROUP IF INCLUD ITERAT JUMPTO KEYCHAR LITDEF LOCATE LOTID MACRO MEAS
MFGDEV MODE OBTAIN OPEN OPERID OUTPUT PAMEAS PARTID PARTRV PARTSN PATH PLANID POP PRCOMP
PREVOP PROCID PROMPT PSTHRU PTBUFF PTMEAS PUSH QISDEF QUALID QUALSN RAPID READ RECALL
REFMNT REPORT RESUME RMEAS ROTAB ROTATE ROTDEF ROTSET SAVE SCNMOD SCNSET SELECT SENSOR
SIMREQT SNSDEF SNSET SNSGRP SNSLCT SNSMNT TECOMP TEXT THLDEF TOL TOOLDF TRANS UNITS VALUE
VFORM WINDEF WKPLAN WRIST WRITE XTERN XTRACT
""".split())

# Label kinds of the subset: nominal and actual features, tolerances, coordinate
# systems, sensors, devices, datums, and DISPLY's vendor formats.
LABEL_KINDS = ("F", "FA", "T", "TA", "D", "DA", "S", "SA", "DID", "DAT", "V")
OUTSIDE_LABEL_KINDS = ("CR", "CZ", "DATT", "DI", "DR", "DS", "DT", "FS", "G", "GS", "M",
                       "MD", "OP", "P", "PC", "PL", "PN", "PR", "PS", "PV", "Q", "QIS", "R",
                       "RT", "SE", "SG", "SS", "SW", "SX", "TL", "U", "VA", "VF", "VL", "VW")

# Functions an expression may call, and how many arguments each takes (lo, hi).
FUNCTIONS: dict[str, tuple[int, int]] = {
    "ABS": (1, 1), "SQRT": (1, 1), "SIN": (1, 1), "COS": (1, 1), "TAN": (1, 1),
    "ASIN": (1, 1), "ACOS": (1, 1), "ATAN": (1, 1), "ATAN2": (2, 2), "EXP": (1, 1),
    "LN": (1, 1), "LOG": (1, 1), "INT": (1, 1), "NINT": (1, 1), "MOD": (2, 2),
    "SIGN": (2, 2), "MN": (2, 64), "MX": (2, 64), "DTOR": (1, 1), "RTOD": (1, 1),
    "REAL": (1, 1), "DBLE": (1, 1), "STR": (1, 1), "CONCAT": (2, 64), "LEN": (1, 1),
}
RELATIONS = ("EQ", "NE", "LT", "LE", "GT", "GE")

# DECL's data types and scopes.
TYPES = ("BOOL", "INTGR", "LONG", "REAL", "DOUBLE", "CHAR")
SCOPES = ("COMMON", "GLOBAL", "LOCAL", "SYSTEM")
