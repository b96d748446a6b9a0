<?xml version="1.0" encoding="UTF-8"?>
<!-- VanDerPol3: x0' = x1, x1' = mu (1 - x0^2) x1 - x0; fixed-step RK4 with 10
     substeps of h/10 per communication step. Source: src/models/VanDerPol.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="VanDerPol3"
  description="Van der Pol oscillator (RK4, 10 substeps per communication step)"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{023d134d-2698-46de-aa8c-dab8376193c2}">
  <CoSimulation
    modelIdentifier="VanDerPol3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="x0" valueReference="1" causality="output" variability="continuous" initial="exact" start="2" description="Position (state)"/>
    <Float64 name="x1" valueReference="2" causality="output" variability="continuous" initial="exact" start="0" description="Velocity (state)"/>
    <Float64 name="mu" valueReference="3" causality="parameter" variability="fixed" start="1" description="Damping"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
