# expect: 2:1: assembly: missing field 'components'
name: missing_components
description: no components key at all
