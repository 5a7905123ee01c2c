#!/usr/bin/env python3
"""Translates ROS 2 interface packages (.msg/.srv/.action) to the IDL that fastddsgen compiles.

    translate-interfaces.py OUT_DIR PACKAGE_DIR...

For each PACKAGE_DIR (its folder name is the package name) every msg/*.msg,
srv/*.srv and action/*.action is translated by rosidl's adapter (Debian
python3-rosidl) to OUT_DIR/<package>/<msg|srv|action>/<Name>.idl, exactly as a
ROS 2 build does. An action's IDL then gets the types rosidl derives from it
(<Name>_SendGoal_Request/_Response, <Name>_GetResult_Request/_Response,
<Name>_FeedbackMessage), built from rosidl_parser's own definition of an
action, so they match what rosidl_typesupport_fastrtps puts on the wire.
Each file gets an include guard and loses its comment (@verbatim) and @unit
annotations, which fastddsgen 2.3 cannot parse and which do not change the
types. A file is rewritten only when its text changes (keeps rebuilds incremental).
"""
import pathlib
import sys
import tempfile

from rosidl_adapter.action import convert_action_to_idl
from rosidl_adapter.msg import convert_msg_to_idl
from rosidl_adapter.srv import convert_srv_to_idl
from rosidl_parser import definition
from rosidl_parser.parser import parse_idl_file

CONVERTERS = {'msg': convert_msg_to_idl, 'srv': convert_srv_to_idl, 'action': convert_action_to_idl}


def idl_type(t):
    if isinstance(t, definition.BasicType):
        return t.typename
    if isinstance(t, definition.NamespacedType):
        return '::'.join(t.namespaces + [t.name])
    raise SystemExit('translate-interfaces: unsupported member type in a derived action type: %r' % (t,))


def struct_text(message, indent):
    s = message.structure
    lines = ['%sstruct %s {' % (indent, s.namespaced_type.name)]
    for m in s.members:
        lines.append('%s  %s %s;' % (indent, idl_type(m.type), m.name))
    lines.append('%s};' % indent)
    return '\n'.join(lines)


def derived_action_types(idl_root, relative):
    """IDL text of the types rosidl derives from the action in idl_root/relative."""
    idl_file = parse_idl_file(definition.IdlLocator(idl_root, relative))
    out = []
    for action in idl_file.content.get_elements_of_type(definition.Action):
        ns = action.namespaced_type.namespaces
        body = [struct_text(action.send_goal_service.request_message, '    '),
                struct_text(action.send_goal_service.response_message, '    '),
                struct_text(action.get_result_service.request_message, '    '),
                struct_text(action.get_result_service.response_message, '    '),
                struct_text(action.feedback_message, '    ')]
        includes = ['#include "%s"' % inc.locator for inc in action.implicit_includes]
        text = '\n'.join(includes) + '\n\n'
        text += ''.join('module %s {\n' % n for n in ns)
        text += '\n'.join(body) + '\n'
        text += ''.join('};\n' for _ in ns)
        out.append(text)
    return '\n'.join(out)


def strip_annotations(text):
    """Removes @verbatim (comments) and @unit annotations.

    fastddsgen 2.3 rejects the comment annotations the adapter writes (string
    literals with escaped quotes or concatenated over several lines); neither
    annotation changes a type or its wire format.
    """
    out = []
    i = 0
    while True:
        j = min([k for k in (text.find('@verbatim', i), text.find('@unit', i)) if k >= 0], default=-1)
        if j < 0:
            out.append(text[i:])
            return ''.join(out)
        out.append(text[i:j])
        k = text.index('(', j)
        depth, in_string = 0, False
        while True:
            c = text[k]
            if in_string:
                if c == '\\':
                    k += 1
                elif c == '"':
                    in_string = False
            elif c == '"':
                in_string = True
            elif c == '(':
                depth += 1
            elif c == ')':
                depth -= 1
                if depth == 0:
                    break
            k += 1
        i = k + 1
        while i < len(text) and text[i] in ' \t':
            i += 1
        if i < len(text) and text[i] == '\n':
            i += 1


def write_if_changed(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists() and path.read_text() == text:
        return
    path.write_text(text)


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    out_dir = pathlib.Path(argv[1]).resolve()
    for package_dir in argv[2:]:
        package_dir = pathlib.Path(package_dir).resolve()
        package = package_dir.name
        for kind, convert in CONVERTERS.items():
            for source in sorted((package_dir / kind).glob('*.' + kind)):
                with tempfile.TemporaryDirectory() as tmp:
                    idl = convert(package_dir, package, source.relative_to(package_dir), pathlib.Path(tmp))
                    text = pathlib.Path(idl).read_text()
                    if kind == 'action':
                        relative = pathlib.Path(package) / kind / (source.stem + '.idl')
                        staged = pathlib.Path(tmp) / 'root' / relative
                        staged.parent.mkdir(parents=True)
                        staged.write_text(text)
                        text += '\n' + derived_action_types(pathlib.Path(tmp) / 'root', relative)
                # Include guards: a type included along several paths must be defined once
                # (ROS 2's own IDL parser de-duplicates includes; fastddsgen's preprocessor does not).
                guard = ('VERTEBRA_IDL_%s_%s_%s' % (package, kind, source.stem)).upper()
                text = '#ifndef %s\n#define %s\n%s\n#endif  // %s\n' % (guard, guard, strip_annotations(text), guard)
                write_if_changed(out_dir / package / kind / (source.stem + '.idl'), text)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
