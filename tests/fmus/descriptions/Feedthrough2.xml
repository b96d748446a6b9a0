<?xml version="1.0" encoding="UTF-8"?>
<!-- Feedthrough2: <T>_out = <T>_in for Real, Integer, Boolean, String and
     Enumeration; outputs follow inputs as soon as they are set.
     Source: src/models/Feedthrough2.c -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Feedthrough2"
  guid="{f24a16d7-3a6a-425d-8864-37dba5bceda1}"
  description="Echoes an input of every FMI 2 type to an output"
  generationTool="mimic tests/fmus (hand-written)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Feedthrough2"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"/>
  <TypeDefinitions>
    <SimpleType name="Level">
      <Enumeration>
        <Item name="Low" value="1"/>
        <Item name="Medium" value="2"/>
        <Item name="High" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi2Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi2Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi2Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="Real_in" valueReference="1" causality="input" variability="continuous">
      <Real start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="Real_out" valueReference="2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="Integer_in" valueReference="3" causality="input" variability="discrete">
      <Integer start="-2147483648"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="Integer_out" valueReference="4" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="Boolean_in" valueReference="5" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Boolean_out" valueReference="6" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="String_in" valueReference="7" causality="input" variability="discrete">
      <String start="hello"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="String_out" valueReference="8" causality="output" variability="discrete" initial="calculated">
      <String/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="Enumeration_in" valueReference="9" causality="input" variability="discrete">
      <Enumeration declaredType="Level" start="3"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="Enumeration_out" valueReference="10" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Level"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="9" dependencies="8"/>
      <Unknown index="11" dependencies="10"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="9" dependencies="8"/>
      <Unknown index="11" dependencies="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
