"""A Principled Volume material from the wisp optics, so that Cycles and
EEVEE render the baked "density" grid: the numbers are the core's
(core/material.py, which says how wisp's optics map onto Cycles'), the
nodes are made here."""

import bpy

from . import props
from .core import material as core

_NODE = "wisp Principled Volume"


def coefficients(p):
    """(k, colour, absorption colour, emission strength, emission colour,
    anisotropy) for Object.wisp p."""
    k, C, Ca, e, ecol = core.principled(p.absorption, tuple(p.scattering_color), p.scattering,
                                        tuple(p.emission_color), p.emission)
    return k, C, Ca, e, ecol, anisotropy(p)


def anisotropy(p):
    """Cycles' Anisotropy for Object.wisp p: its phase's mean cosine
    (0 without the library)."""
    return core.anisotropy(p.phase, props.phase_params(p))


def setup(ob):
    """Creates or updates ob's wisp material (one per object)."""
    p = ob.wisp
    name = "wisp " + ob.name
    mat = ob.data.materials[0] if ob.data.materials else None
    if mat is None or not mat.get("wisp"):
        mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
        mat["wisp"] = True
        if ob.data.materials:
            ob.data.materials[0] = mat
        else:
            ob.data.materials.append(mat)
    mat.use_nodes = True
    nt = mat.node_tree
    pv = nt.nodes.get(_NODE)
    if pv is None:
        nt.nodes.clear()
        out = nt.nodes.new("ShaderNodeOutputMaterial")
        out.location = (300, 0)
        pv = nt.nodes.new("ShaderNodeVolumePrincipled")
        pv.name = _NODE
        nt.links.new(pv.outputs["Volume"], out.inputs["Volume"])
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.name = "wisp density"
        attr.attribute_name = "density"
        attr.location = (-500, -300)
        mul = nt.nodes.new("ShaderNodeMath")
        mul.name = "wisp emission"
        mul.operation = "MULTIPLY"
        mul.location = (-250, -300)
        nt.links.new(attr.outputs["Fac"], mul.inputs[0])
        nt.links.new(mul.outputs["Value"], pv.inputs["Emission Strength"])
    k, C, Ca, e, ecol, g = coefficients(p)
    pv.inputs["Density"].default_value = k
    pv.inputs["Density Attribute"].default_value = "density"
    pv.inputs["Color"].default_value = (*C, 1.0)
    pv.inputs["Absorption Color"].default_value = (*Ca, 1.0)
    pv.inputs["Anisotropy"].default_value = g
    pv.inputs["Emission Color"].default_value = (*ecol, 1.0)
    nt.nodes["wisp emission"].inputs[1].default_value = e
    return mat
