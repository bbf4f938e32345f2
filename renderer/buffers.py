"""Named GPU buffers reused frame after frame, each with the vertex arrays drawn from it."""
from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np


@dataclass
class _View:
    """A vertex array of another program over a pooled buffer, and what it was made over."""

    buffer: moderngl.Buffer
    index: moderngl.Buffer | None
    array: moderngl.VertexArray


class BufferPool:
    """Dynamic buffers by name, written each frame and regrown (to twice the need) when outgrown.

    A buffer ``name`` has its own vertex array (``upload``) and may have others, for other
    programs or another index (``view``); those are remade when the buffer was regrown.
    """

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.buffers: dict[str, moderngl.Buffer] = {}
        self._arrays: dict[str, moderngl.VertexArray] = {}
        self._views: dict[tuple[str, int], _View] = {}

    def upload(self, name: str, data: np.ndarray, program: moderngl.Program, layout: str, attributes: tuple,
               index: np.ndarray | None = None) -> moderngl.VertexArray:
        """Write ``data`` (and ``index``, as ``name + "/index"``) and return the buffer's vertex array."""
        data = np.ascontiguousarray(data, dtype=np.float32)
        buffer = self.buffers.get(name)
        index_name = name + "/index"
        grow = buffer is None or buffer.size < data.nbytes
        if index is not None:
            index = np.ascontiguousarray(index, dtype=np.uint32)
            index_buffer = self.buffers.get(index_name)
            grow = grow or index_buffer is None or index_buffer.size < index.nbytes
        if grow:
            for key in (name, index_name):
                if key in self.buffers:
                    self.buffers.pop(key).release()
            if name in self._arrays:
                self._arrays.pop(name).release()
            buffer = self.buffers[name] = self.ctx.buffer(reserve=max(data.nbytes, 16) * 2, dynamic=True)
            index_buffer = None
            if index is not None:
                index_buffer = self.buffers[index_name] = self.ctx.buffer(reserve=max(index.nbytes, 16) * 2, dynamic=True)
            self._arrays[name] = self.ctx.vertex_array(program, [(buffer, layout, *attributes)], index_buffer=index_buffer,
                                                       index_element_size=4)
        buffer.write(data)
        if index is not None:
            self.buffers[index_name].write(index)
        return self._arrays[name]

    def view(self, name: str, program: moderngl.Program, layout: str, attributes: tuple,
             index: moderngl.Buffer | None = None) -> moderngl.VertexArray:
        """``program``'s vertex array over buffer ``name``, indexed by ``index`` (default: the
        buffer's own index), kept until the buffer or the index changes."""
        buffer = self.buffers[name]
        if index is None:
            index = self.buffers.get(name + "/index")
        key = name, program.glo
        cached = self._views.get(key)
        if cached is None or cached.buffer is not buffer or cached.index is not index:
            if cached is not None:
                cached.array.release()
            array = self.ctx.vertex_array(program, [(buffer, layout, *attributes)], index_buffer=index, index_element_size=4)
            cached = self._views[key] = _View(buffer, index, array)
        return cached.array

    def release(self) -> None:
        for view in self._views.values():
            view.array.release()
        for array in self._arrays.values():
            array.release()
        for buffer in self.buffers.values():
            buffer.release()
        self._views.clear()
        self._arrays.clear()
        self.buffers.clear()
